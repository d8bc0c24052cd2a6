# sherd_base: the vocabulary every stage shares (vectors, errors, random numbers).
sherd_stage(base
  SOURCES rng.cpp shell_quote.cpp checksum.cpp xml.cpp cancel.cpp roots.cpp
  TESTS rng_test.cpp checksum_test.cpp
  DEPS fmt::fmt Threads::Threads)
