#pragma once

#include <stdexcept>
#include <string>

namespace sherd {

//! Base of every error sherd reports to a user: the message is one line that
//! names the file or field and says how to fix it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A file that is missing, unreadable, corrupt or of the wrong kind.
class InputError : public Error {
 public:
  using Error::Error;
};

//! A configuration value or command-line flag that is out of range or unknown.
class ConfigError : public Error {
 public:
  using Error::Error;
};

//! A geometric precondition that does not hold (open mesh, empty sector, ...).
class GeometryError : public Error {
 public:
  using Error::Error;
};

//! No usable OpenSCAD engine, or an engine that does not behave.
class EngineError : public Error {
 public:
  using Error::Error;
};

//! Writing an output file failed.
class OutputError : public Error {
 public:
  using Error::Error;
};

//! The run was stopped by SIGINT or SIGTERM (Ctrl-C): finished files are kept,
//! unfinished ones removed; the CLI exits with 130.
class Interrupted : public Error {
 public:
  using Error::Error;
};

}  // namespace sherd
