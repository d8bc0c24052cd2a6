// sherd shell and core library: OpenSCAD 2021.01 and 2025.
// shell.scad, core.scad and core_section_K.scad `use` this file; the offset
// surfaces (outer, inner, core) come from sherd as STL. Edit freely.

// sherd_hole: the magnet-hole prism the pieces use too.
use <puzzle.scad>

// The shell: the outer solid minus the cavity (the inward offset at t). At an
// open mouth the cavity surface pokes out through the outer cap, so the
// difference leaves the mouth open with a rim of width t.
module sherd_shell(outer, inner) {
  difference() {
    import(outer, convexity = 10);
    import(inner, convexity = 10);
  }
}

// The half-space below a plane: `frame` maps +z to the plane's normal and the
// origin to a point of the plane; `size` exceeds the model's extent.
module sherd_below(frame, size) {
  multmatrix(frame) translate([-size, -size, -2 * size]) cube(2 * size);
}

// The core: the offset at t + clearance, clipped below the mouth plane (open
// vessels: it fills the cavity up to the rim), minus the spindle hole along z
// and, optionally, everything below z = bottom_z (a flat bottom).
//   holes:  magnet holes [[axis, r0, r1, radius, origin], ...]: a prism of
//           hole_sides sides circumscribing the circle, along the line
//           origin + t axis from t = r0 to r1 (the same lines as the pieces'
//           holes, so the magnets face each other across the gap).
//   fused:  base pieces fused to the core, [[sector_points, sector_faces], ...]:
//           the artefact's solid (outer, a closed surface) within each sector,
//           so the piece, the gap under it and the core are one solid.
//   grooves: guide-line polyhedra [[points, faces], ...] cut into the surface.
module sherd_core(core, spindle_d, size, frame = undef, bottom_z = undef, holes = [], fused = [], outer = undef,
                  grooves = [], hole_sides = 32) {
  difference() {
    union() {
      if (is_undef(frame)) import(core, convexity = 10);
      else intersection() {
        import(core, convexity = 10);
        sherd_below(frame, size);
      }
      for (f = fused) intersection() {
        import(outer, convexity = 10);
        polyhedron(points = f[0], faces = f[1]);
      }
    }
    if (spindle_d > 0) cylinder(d = spindle_d, h = 4 * size, center = true, $fn = 64);
    if (!is_undef(bottom_z)) translate([-size, -size, bottom_z - 2 * size]) cube(2 * size);
    for (h = holes) sherd_hole(h[0], h[1], h[2], h[3], hole_sides, is_undef(h[4]) ? [0, 0, 0] : h[4]);
    for (g = grooves) polyhedron(points = g[0], faces = g[1]);
  }
}

// The wedge between the vertical half-planes at angles a0 < a1 (degrees) through the z axis,
// from z0 to z1 (undef: beyond the model).
module sherd_wedge(a0, a1, size, z0 = undef, z1 = undef) {
  n = max(2, ceil((a1 - a0) / 10));
  lo = is_undef(z0) ? -2 * size : z0;
  hi = is_undef(z1) ? 2 * size : z1;
  translate([0, 0, lo]) linear_extrude(height = hi - lo)
    polygon(concat([[0, 0]], [for (i = [0 : n]) 2 * size * [cos(a0 + (a1 - a0) * i / n), sin(a0 + (a1 - a0) * i / n)]]));
}

// Alignment-pin holes centred on the half-plane at angle a; each site is
// [radius, z]; a hole reaches len / 2 into each neighbouring section.
module sherd_pin_holes(a, sites, d, len) {
  for (s = sites)
    rotate([0, 0, a]) translate([s[0], 0, s[1]]) rotate([-90, 0, 0])
      cylinder(d = d, h = len, center = true, $fn = 24);
}

// Section k of K (the wedge from 360 k / K to 360 (k + 1) / K degrees) with
// the pin holes of both cut faces, laid on its first cut face (z = 0) for
// printing. sites[j] holds the pin sites of the face at 360 j / K degrees.
// A tier of the wedge (a core too tall for the bed) lies between the horizontal
// cuts z0 and z1 (undef: the core's end), with vertical pin holes at the [x, y]
// of pins0 and pins1 reaching len / 2 into the tier below and above.
module sherd_core_section(core, k, K, spindle_d, size, sites, pin_d, pin_len, frame = undef, bottom_z = undef,
                          holes = [], fused = [], outer = undef, grooves = [], hole_sides = 32,
                          z0 = undef, z1 = undef, pins0 = [], pins1 = []) {
  a0 = 360 * k / K;
  a1 = 360 * (k + 1) / K;
  rotate([90, 0, 0]) rotate([0, 0, -a0])
    difference() {
      intersection() {
        sherd_core(core, spindle_d, size, frame, bottom_z, holes, fused, outer, grooves, hole_sides);
        sherd_wedge(a0, a1, size, z0, z1);
      }
      sherd_pin_holes(a0, sites[k], pin_d, pin_len);
      sherd_pin_holes(a1, sites[(k + 1) % K], pin_d, pin_len);
      for (p = pins0) translate([p[0], p[1], z0]) cylinder(d = pin_d, h = pin_len, center = true, $fn = 24);
      for (p = pins1) translate([p[0], p[1], z1]) cylinder(d = pin_d, h = pin_len, center = true, $fn = 24);
    }
}
