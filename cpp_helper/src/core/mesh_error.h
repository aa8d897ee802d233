// Exceptions of the helper. The bindings translate them into the Python classes of
// sspq_workbench.errors, so every failure reaches the user as a Python exception whose
// message says what is wrong and where; nothing here may abort the process.
#pragma once
#include <stdexcept>
#include <string>

namespace sspq {

// The mesh given cannot be used (shapes, NaN, indices, degenerate faces, topology).
struct InvalidMeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A mesh file cannot be read or written.
struct MeshIOError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The work asked for would exceed a documented size limit (estimated before it starts, or
// found on the way); the message says what and by how much.
struct ResourceLimitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sspq
