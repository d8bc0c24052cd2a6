// puzzle.scad: the modules every piece_NN.scad written by sherd calls.
//
// A piece is the artefact's shell intersected with a spherical sector: the
// cone from the centre O (the origin) over one fragment of the fracture
// pattern, between a near radius inside the core and a far radius beyond the
// artefact. Runs on OpenSCAD 2021.01 and 2025 (list comprehensions only, no
// newer built-ins).
//
// OpenSCAD wants polyhedron faces clockwise seen from outside; sherd stores
// triangles counter-clockwise seen from outside, so faces are reversed here.

// The sector polyhedron.
//   dirs:      unit vectors from O; the first n_outline are the fragment's
//              outline (counter-clockwise seen from outside), the rest are
//              Steiner points inside it.
//   cap:       triangles over dirs, counter-clockwise seen from outside; used
//              for the near cap (radius r_near) and the far cap (r_far). The
//              caps are flat between points, so r_far must leave room
//              (sherd chooses it so every flat triangle clears the artefact).
module sherd_sector(dirs, cap, n_outline, r_near, r_far) {
  n = len(dirs);
  near_cap = [for (t = cap) [t[0], t[1], t[2]]];
  far_cap = [for (t = cap) [n + t[0], n + t[2], n + t[1]]];
  // One planar quad per outline edge (in the plane through O and the edge's
  // great circle), as two triangles so rounding cannot make it non-planar.
  walls = [for (i = [0 : n_outline - 1], k = [0 : 1])
             let (j = (i + 1) % n_outline)
             k == 0 ? [i, n + i, n + j] : [i, n + j, j]];
  polyhedron(points = concat([for (d = dirs) r_near * d], [for (d = dirs) r_far * d]),
             faces = concat(near_cap, far_cap, walls));
}

// Corner order of a kerf slab, like a unit cube's (x + 2y + 4z): x radial
// (near, far), y along the edge (start, end), z across the wall.
sherd_box_faces = [[1, 3, 2, 0], [6, 7, 5, 4], [4, 5, 1, 0], [3, 7, 6, 2], [2, 6, 4, 0], [5, 7, 3, 1]];

// The gap between neighbouring pieces: everything within kerf/2 of the
// fracture surface (the walls of all outline edges). Each wall becomes a slab
// that ends exactly at its two radial corner lines, so it never notches the
// piece at a reflex corner; at reflex corners a post (a prism circumscribing a
// cylinder of radius kerf/2 around the corner line) rounds the gap, so the gap
// stays kerf wide along ragged fracture lines too. Neighbours cut the same
// slabs from their side.
module sherd_kerf_walls(outline, r_near, r_far, kerf, sides = 12) {
  m = len(outline);
  h = kerf / 2;
  r0 = 0.5 * r_near;   // past the near cap, inside the core
  r1 = 1.05 * r_far;   // past the far cap
  for (i = [0 : m - 1]) {
    a = outline[i];
    b = outline[(i + 1) % m];
    nrm = cross(a, b) / norm(cross(a, b));
    polyhedron(points = [for (k = [0 : 7])
                           (k % 2 == 1 ? r1 : r0) * (floor(k / 2) % 2 == 1 ? b : a)
                           + (k >= 4 ? h : -h) * nrm],
               faces = sherd_box_faces);
  }
  for (i = [0 : m - 1]) {
    p = outline[(i + m - 1) % m];
    q = outline[i];
    r = outline[(i + 1) % m];
    // p . (q x r) < 0: the outline turns right at q, a reflex corner. Convex
    // corners need no post: the two slabs already cover them.
    if (p * cross(q, r) < 0) sherd_hole(q, r0, r1, h, sides);
  }
}

// A prism around the line origin + t axis (axis a unit vector), from t = r0 to
// r1, circumscribing a cylinder of radius h: the kerf's posts (radial lines,
// origin O), the pieces' magnet holes and (through shell.scad) the core's, so
// a piece's hole and the core's hole on the same axis share their corners.
// Magnet holes run along the inner face's normal, so their origin is not O.
module sherd_hole(axis, r0, r1, h, sides, origin = [0, 0, 0]) {
  u0 = cross(axis, abs(axis[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0]);
  u = u0 / norm(u0);
  w = cross(axis, u);
  rho = h / cos(180 / sides);
  points = [for (ring = [0 : 1], j = [0 : sides - 1])
              origin + (ring == 0 ? r0 : r1) * axis + rho * (cos(360 * j / sides) * u + sin(360 * j / sides) * w)];
  faces = concat([[for (j = [0 : sides - 1]) j]],
                 [[for (j = [sides - 1 : -1 : 0]) sides + j]],
                 [for (j = [0 : sides - 1]) [j, sides + j, sides + (j + 1) % sides, (j + 1) % sides]]);
  polyhedron(points = points, faces = faces);
}

// The shell inside the sector, minus the kerf.
//   taken: loose parts of neighbouring sectors this piece receives (pattern.adopt),
//          [[dirs, cap, n_outline, box_dirs, box_cap, box_n_outline, r0, r1], ...]:
//          the shell in the neighbour's sector (as in its .scad) inside the box, a
//          sector from r0 to r1. The shell is imported once and cut by the union, so
//          the part and this piece are one solid.
//   taken_regions: loose parts too close to the rest of their piece for a box,
//          [[dirs, cap, n_outline, file], ...]: the shell in the neighbour's sector
//          inside the STL `file` (the part's own surface, grown a little).
module sherd_piece_body(shell_file, dirs, cap, n_outline, r_near, r_far, kerf = 0, taken = [],
                        taken_regions = []) {
  difference() {
    intersection() {
      import(shell_file);
      union() {
        sherd_sector(dirs, cap, n_outline, r_near, r_far);
        // Each part reaches 0.005 mm across the neighbour's walls (within
        // verify.sector_tolerance), so it overlaps this sector instead of touching
        // it (touching faces leave seams).
        for (t = taken) intersection() {
          sherd_sector(t[3], t[4], t[5], t[6], t[7]);
          union() {
            sherd_sector(t[0], t[1], t[2], r_near, r_far);
            sherd_kerf_walls([for (i = [0 : t[2] - 1]) t[0][i]], r_near, r_far, 0.01);
          }
        }
        for (t = taken_regions) intersection() {
          import(t[3]);
          union() {
            sherd_sector(t[0], t[1], t[2], r_near, r_far);
            sherd_kerf_walls([for (i = [0 : t[2] - 1]) t[0][i]], r_near, r_far, 0.01);
          }
        }
      }
    }
    if (kerf > 0) sherd_kerf_walls([for (i = [0 : n_outline - 1]) dirs[i]], r_near, r_far, kerf);
  }
}

// One piece: the shell inside the sector, minus the kerf, minus the magnet
// holes and the engraved number.
//   holes:       [[axis, r0, r1, radius, origin], ...]: a blind hole along
//                the line origin + t axis from t = r0 to r1 (axis: the inner
//                face's normal, see sherd_hole), a prism of
//                hole_sides sides circumscribing the circle of that radius
//                (so the magnet always fits); sherd starts r0 in the air
//                inside the inner face and ends r1 at the hole's bottom, the
//                magnet's height plus clearance below the face.
//   paper_holes: the paper's construction, [[axis, radius, offset, length], ...]:
//                a cylinder from O along axis intersected with the piece,
//                moved offset mm towards O, subtracted (the hole then ends
//                offset mm before the outer face).
//   engraving:   [[points, faces], ...] polyhedra cut into the inner face.
//   taken:       as sherd_piece_body's.
module sherd_piece(shell_file, dirs, cap, n_outline, r_near, r_far, kerf = 0, holes = [], paper_holes = [],
                   engraving = [], hole_sides = 32, taken = [], taken_regions = []) {
  difference() {
    sherd_piece_body(shell_file, dirs, cap, n_outline, r_near, r_far, kerf, taken, taken_regions);
    for (h = holes) sherd_hole(h[0], h[1], h[2], h[3], hole_sides, is_undef(h[4]) ? [0, 0, 0] : h[4]);
    for (h = paper_holes)
      translate(-h[2] * h[0]) intersection() {
        sherd_piece_body(shell_file, dirs, cap, n_outline, r_near, r_far, kerf, taken, taken_regions);
        sherd_hole(h[0], 0, h[3], h[1], hole_sides);
      }
    for (e = engraving) polyhedron(points = e[0], faces = e[1]);
  }
}
