#pragma once

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A closed, oriented, manifold surface (a level set) with fewer triangles:
//! edge collapses that keep it closed, manifold and oriented, fold no
//! triangle over and make no needle, while every vertex of `mesh` stays
//! within `max_error` mm of the result. The result's vertices are vertices of
//! `mesh`. `mesh` itself when it is not closed and oriented, or max_error is 0.
TriMesh simplify_closed(const TriMesh& mesh, double max_error);

}  // namespace sherd
