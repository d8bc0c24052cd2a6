// params.scad: parameters shared by every piece; edit here to change them all.
// puzzle saltdean-urn, 16 pieces

// The shell (the artefact's 10 mm skin), relative to this folder.
shell_file = "../mesh/shell.stl";
// Sectors run from r_near (inside the core) to r_far (beyond the artefact), mm from O.
r_near = 40;
r_far = 400;
// Gap between neighbouring pieces, mm (0: pieces fit exactly).
kerf = 0.5;
magnet_diameter = 6;
magnet_depth = 4;
