#pragma once

#include <cstddef>

#include "sherd/mesh/mesh.h"

namespace sherd {

//! A closed, oriented, manifold surface (a level set) with fewer triangles:
//! edge collapses that keep it closed, manifold and oriented, fold no
//! triangle over and make no needle, while every vertex of `mesh` stays
//! within `max_error` mm of the result. The result's vertices are vertices of
//! `mesh`. `mesh` itself when it is not closed and oriented, or max_error is 0.
//! Above `halves_above` triangles the two halves of the surface (across its longest axis)
//! are simplified side by side, the edges where they meet kept (a few % more triangles,
//! half the time on two cores).
TriMesh simplify_closed(const TriMesh& mesh, double max_error, std::size_t halves_above = 200000);

}  // namespace sherd
