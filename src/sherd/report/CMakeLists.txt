# sherd_report: the drawings for people: pattern map, assembly sheet, contact sheet of the search.
sherd_stage(report
  SOURCES pattern_svg.cpp assembly_svg.cpp contact_sheet.cpp
  TESTS pattern_svg_test.cpp assembly_test.cpp search_test.cpp
  DEPS sherd_fracture sherd_search fmt::fmt)
