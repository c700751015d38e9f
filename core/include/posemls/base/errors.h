#pragma once
// Typed errors thrown by core. Every message names the file (when there is one),
// the element and what was expected, e.g.
//   rig 'arm.json': handle 3 'forearm': parent 'elbw' does not exist

#include <stdexcept>
#include <string>

namespace posemls {

/// Base of every error core throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A mesh file could not be read or written (missing, malformed, out-of-range index, NaN...).
class MeshIoError : public Error {
 public:
  using Error::Error;
};

/// A rig or pose file, or a rig built in code, is invalid.
class RigError : public Error {
 public:
  using Error::Error;
};

/// A project file is invalid or could not be written.
class ProjectError : public Error {
 public:
  using Error::Error;
};

/// The deformer was given inputs it cannot work with (sizes that do not match, ...).
class SolveError : public Error {
 public:
  using Error::Error;
};

/// A glTF export could not be produced or written.
class ExportError : public Error {
 public:
  using Error::Error;
};

}  // namespace posemls
