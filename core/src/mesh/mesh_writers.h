#pragma once
// Private to core: the bytes saveMesh writes, built whole in memory so that saveMesh can
// hand them to writeFileAtomically (a cut-off file never replaces a good one).

#include <string>
#include <vector>

#include "posemls/mesh/mesh.h"

namespace posemls::detail {

/// The OBJ text of `mesh`: a comment line, "v x y z" (max_digits10 digits, so reading
/// back gives the same floats), "vn" lines when `normals` is given (#V, as positions),
/// and "f a b c" (1-based; "a//a" with normals). Does not validate `mesh`.
std::string objText(const Mesh& mesh, const std::vector<Eigen::Vector3f>* normals);

/// The binary little-endian PLY bytes of `mesh`: float32 x y z [nx ny nz] per vertex,
/// faces as uchar 3 + int32 indices. Does not validate `mesh`.
std::string plyBytes(const Mesh& mesh, const std::vector<Eigen::Vector3f>* normals);

}  // namespace posemls::detail
