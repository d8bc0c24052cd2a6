# What a user sees: the sherd command line, run as a user would.
set(SHERD $<TARGET_FILE:sherd>)
set(CLI ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME cli.help COMMAND ${SHERD} --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "build.*prepare.*pattern")
add_test(NAME cli.version COMMAND ${SHERD} --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^sherd [0-9]+\\.[0-9]+")
add_test(NAME cli.config-lists-defaults COMMAND ${SHERD} config)
set_tests_properties(cli.config-lists-defaults PROPERTIES PASS_REGULAR_EXPRESSION "pattern.pieces +16")

# Bad input: a one-line error naming the file or field, and a non-zero exit (tests/cli/expect_error.sh).
function(sherd_cli_error name regex)
  add_test(NAME cli.error.${name} COMMAND bash ${CLI}/expect_error.sh "${regex}" ${ARGN})
endfunction()
sherd_cli_error(missing-config "missing.json: cannot open" ${SHERD} build ${CLI}/missing.json)
sherd_cli_error(missing-input "nope.stl: .*(not|no such|missing)" ${SHERD} prepare ${CLI}/data/missing_input.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-missing)
sherd_cli_error(corrupt-input "corrupt.stl" ${SHERD} prepare ${CLI}/data/corrupt.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-corrupt)
sherd_cli_error(unknown-format "cube.xyz" ${SHERD} prepare ${CLI}/data/unknown_format.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-fmt)
sherd_cli_error(empty-mesh "empty.stl" ${SHERD} prepare ${CLI}/data/empty.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-empty)
sherd_cli_error(open-mesh "open_box.stl is not closed: [0-9]+ boundary edges" ${SHERD} prepare ${CLI}/data/open.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-open)
sherd_cli_error(too-few-pieces "pattern.pieces = 1 is out of range: use 2 to 1000" ${SHERD} pattern ${CLI}/data/cube.json -n 1 -o ${CMAKE_CURRENT_BINARY_DIR}/out-too-few-pieces)
sherd_cli_error(too-many-pieces "pattern.pieces = 1001 is out of range" ${SHERD} pattern ${CLI}/data/cube.json -n 1001 -o ${CMAKE_CURRENT_BINARY_DIR}/out-too-many-pieces)
sherd_cli_error(zero-height "mesh.height = 0 must be > 0" ${SHERD} prepare ${CLI}/data/cube.json --height 0 -o ${CMAKE_CURRENT_BINARY_DIR}/out-zero-height)
sherd_cli_error(negative-height "mesh.height = -3 must be > 0" ${SHERD} prepare ${CLI}/data/cube.json --height=-3 -o ${CMAKE_CURRENT_BINARY_DIR}/out-negative-height)
sherd_cli_error(unknown-key "unknown key \"pattern.piece\"; did you mean \"pattern.pieces\"" ${SHERD} build ${CLI}/data/typo.json)
sherd_cli_error(bad-set "--set pattern: expected KEY=VALUE" ${SHERD} build ${CLI}/data/cube.json --set pattern -o ${CMAKE_CURRENT_BINARY_DIR}/out-bad-set)
sherd_cli_error(no-vdb-module "cannot load sherd's OpenVDB module .*/nonexistent/libsherd_vdb.so.*SHERD_VDB_MODULE"
                env SHERD_VDB_MODULE=/nonexistent/libsherd_vdb.so ${SHERD} prepare ${CLI}/data/open.json --set shell.mode=solidify -o ${CMAKE_CURRENT_BINARY_DIR}/out-vdb)
sherd_cli_error(no-engine "no OpenSCAD engine found: .*bootstrap" env PATH=/nonexistent ${SHERD} render ${CLI}/data/cube.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-no-engine)
# Which engine renders and why, in one line, for a copied binary, a checkout without
# `npm ci`, an installed prefix and SHERD_ROOT; CGAL only with a warning and the fix.
add_test(NAME cli.engine-choice-is-told
         COMMAND bash ${CLI}/engine_choice.sh ${SHERD} $<TARGET_FILE:sherd_vdb> ${CMAKE_SOURCE_DIR})

# End-to-end: a real 8-piece puzzle of a low-resolution urn with the default
# engine, and a 4-piece one of a tiny urn with the CGAL engine, checked on the STLs.
add_test(NAME e2e.voronoi-8-default-engine
         COMMAND bash ${CLI}/e2e.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-default 8 3000 auto)
add_test(NAME e2e.voronoi-4-cgal
         COMMAND bash ${CLI}/e2e.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-cgal 4 600 cgal)
set_tests_properties(e2e.voronoi-8-default-engine e2e.voronoi-4-cgal PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The paper's own fracture: a 16-piece hierarchical puzzle (Fig. 10 settings) rendered and verified.
add_test(NAME e2e.hierarchical-16-default-engine
         COMMAND bash ${CLI}/e2e.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-hier 16 3000 auto hierarchical)
set_tests_properties(e2e.hierarchical-16-default-engine PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# A centre outside the solid (an arch: its box centre lies under it) leaves
# sectors empty: sherd names them before rendering and offers an inner centre.
add_test(NAME cli.empty-sectors-are-named
         COMMAND bash ${CLI}/expect_error.sh "2 of 16 sectors hold no material \\(piece_04, piece_07\\).*--centre interior"
                 bash -c "${SHERD} prepare ${CLI}/data/arch.json -o ${CMAKE_CURRENT_BINARY_DIR}/arch 2>/dev/null && ${SHERD} pattern ${CLI}/data/arch.json -o ${CMAKE_CURRENT_BINARY_DIR}/arch 2>/dev/null && ${SHERD} plan ${CLI}/data/arch.json -o ${CMAKE_CURRENT_BINARY_DIR}/arch")
add_test(NAME cli.interior-centre-fills-every-sector
         COMMAND bash -c "${SHERD} prepare ${CLI}/data/arch.json --centre interior -o ${CMAKE_CURRENT_BINARY_DIR}/arch-in && ${SHERD} pattern ${CLI}/data/arch.json -o ${CMAKE_CURRENT_BINARY_DIR}/arch-in && ${SHERD} plan ${CLI}/data/arch.json --centre interior -o ${CMAKE_CURRENT_BINARY_DIR}/arch-in")
set_tests_properties(cli.interior-centre-fills-every-sector PROPERTIES PASS_REGULAR_EXPRESSION "plan: 16 sectors" FAIL_REGULAR_EXPRESSION "error")

# From a raw scan: shell, core with spindle hole and sections, pieces.
add_test(NAME e2e.solidify-scan-8-pieces-core-sections
         COMMAND bash ${CLI}/e2e_solidify.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-solidify)
set_tests_properties(e2e.solidify-scan-8-pieces-core-sections PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)

# The same seed twice gives byte-identical STLs, and the output folder's Makefile (make -B, in
# a copy without the files' times) renders every part byte-identical to sherd's: an open scan
# solidified, with core sections, tiers, guide-line grooves, chunks and magnets.
add_test(NAME e2e.reproducible-open-scan
         COMMAND bash ${CLI}/reproducible.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-reproducible)
set_tests_properties(e2e.reproducible-open-scan PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "ok: two builds.*ok: make -B")

# A closed solid thin on average but with no cavity around O (a thin-limbed figurine) gets a core.
add_test(NAME cli.thin-solid-gets-a-core
         COMMAND bash ${CLI}/thin_solid.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thin-solid)
set_tests_properties(cli.thin-solid-gets-a-core PROPERTIES PASS_REGULAR_EXPRESSION "thin-solid-ok" TIMEOUT 300)

# A points-only scan is reconstructed into a closed solid and hollowed; a sparse one fails in one line.
add_test(NAME cli.point-cloud-is-reconstructed
         COMMAND bash ${CLI}/point_cloud.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/point-cloud)
set_tests_properties(cli.point-cloud-is-reconstructed PROPERTIES PASS_REGULAR_EXPRESSION "point-cloud-ok" TIMEOUT 300)
# A single view of points (one side of a pebble) is meshed open and solidified: a puzzle.
add_test(NAME cli.partial-view-points-become-an-open-scan
         COMMAND bash ${CLI}/partial_view.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/partial-view)
set_tests_properties(cli.partial-view-points-become-an-open-scan PROPERTIES PASS_REGULAR_EXPRESSION "partial-view-ok" TIMEOUT 300)
# A sparse cloud all round an object (1500 points) is meshed closed through its points: a puzzle.
add_test(NAME cli.sparse-points-close-into-a-puzzle
         COMMAND bash ${CLI}/sparse_cloud.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/sparse-cloud)
set_tests_properties(cli.sparse-points-close-into-a-puzzle PROPERTIES PASS_REGULAR_EXPRESSION "sparse-cloud-ok" TIMEOUT 300)
# The same with a cap of it unsampled (1600 points left; no front closes them): wrapped, a puzzle.
add_test(NAME cli.sparse-points-with-an-unsampled-cap-are-wrapped
         COMMAND bash ${CLI}/sparse_cloud.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/sparse-cloud-cap 24)
set_tests_properties(cli.sparse-points-with-an-unsampled-cap-are-wrapped PROPERTIES PASS_REGULAR_EXPRESSION "sparse-cloud-ok" TIMEOUT 300)
sherd_cli_error(too-few-points "few.xyz: holds 3 points and no faces: too few to reconstruct a surface from \\(at least 100\\); reconstruct a surface first \\(MeshLab"
                ${SHERD} prepare ${CLI}/data/few_points.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-few-points)

# A closed thin-walled hollow shell (3 mm walls) is solidified from its outer side: a 10 mm shell and a core.
add_test(NAME cli.thin-hollow-solidifies-its-outer-side
         COMMAND bash ${CLI}/thin_hollow.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thin-hollow ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.thin-hollow-solidifies-its-outer-side PROPERTIES PASS_REGULAR_EXPRESSION "thin-hollow-ok" TIMEOUT 600)

# A vessel with a 6 mm wall (inside and out) and two handles as separate shells: built 10 mm in
# from its outer wall, with the handles, to a passing puzzle.
add_test(NAME cli.thin-vessel-builds-from-its-outer-wall
         COMMAND bash ${CLI}/thin_vessel.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thin-vessel ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.thin-vessel-builds-from-its-outer-wall PROPERTIES PASS_REGULAR_EXPRESSION "thin-vessel-ok" TIMEOUT 300)
# A closed low-poly cup with a 20 mm wall and a handle: a vessel (O in its cavity), not a solid.
add_test(NAME cli.closed-thick-cup-is-a-vessel
         COMMAND bash ${CLI}/thick_cup.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thick-cup ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.closed-thick-cup-is-a-vessel PROPERTIES PASS_REGULAR_EXPRESSION "thick-cup-ok" TIMEOUT 300)
add_test(NAME cli.thin-open-jar-in-parts-builds-from-its-outer-sheet
         COMMAND bash ${CLI}/open_jar_in_parts.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/open-jar ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.thin-open-jar-in-parts-builds-from-its-outer-sheet PROPERTIES PASS_REGULAR_EXPRESSION "open-jar-ok" TIMEOUT 300)

# No room for a puzzle, said at once in prepare (the search took minutes to say less): a 3 mm wall
# kept as the shell (shell.mode given) has no room for a magnet; a closed bent slab 8 mm thick
# (a relief) none for a 10 mm shell and a core.
sherd_cli_error(thin-wall-kept-has-no-room-for-magnets "the shell.s wall is 2.9 mm thick \\(mean\\), thinner than a magnet hole and its skin \\(5.8 mm.*shell.mode=auto"
                ${SHERD} prepare ${CLI}/data/thin_wall_given.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-thin-wall-given)
sherd_cli_error(thin-slab-has-no-room-for-a-shell "the scan is a thin surface, about 8.0 mm thick at its thickest .*too thin for a 10 mm shell and a core"
                ${SHERD} prepare ${CLI}/data/thin_slab.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-thin-slab)

# pattern.seed "auto": search, record the choice, and the estimates agree with the STLs within 2 %.
add_test(NAME e2e.search-auto-seed-estimates-match-stls
         COMMAND bash ${CLI}/e2e_search.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-search)
set_tests_properties(e2e.search-auto-seed-estimates-match-stls PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# A real scan (the Stanford bunny from npm): solidified, 6 pieces, 2 base pieces.
add_test(NAME e2e.bunny-scan-solidified
         COMMAND bash ${CLI}/e2e_bunny.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-bunny)
set_tests_properties(e2e.bunny-scan-solidified PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# --preview: the paper's 800-face preview shell, a separate output folder, verified.
add_test(NAME e2e.preview-800-triangles
         COMMAND bash -c "cd ${CMAKE_CURRENT_BINARY_DIR} && ${SHERD} build ${CLI}/data/preview.json --preview && test -f out/preview-urn-preview/manifest.json && grep -q '\"ok\": true' out/preview-urn-preview/manifest.json && echo preview-ok")
set_tests_properties(e2e.preview-800-triangles PROPERTIES PASS_REGULAR_EXPRESSION "preview shell: [0-9]+ of [0-9]+ triangles.*preview-ok" TIMEOUT 600 RUN_SERIAL TRUE)

# `make paper-patterns`: the paper's three presets drawn side by side.
add_test(NAME cli.paper-patterns
         COMMAND bash -c "SHERD=${SHERD} bash ${PROJECT_SOURCE_DIR}/scripts/paper-patterns.sh ${CMAKE_CURRENT_BINARY_DIR}/paper-patterns && for f in fig6b fig6e fig10; do grep -c 'class=\"fragment\"' ${CMAKE_CURRENT_BINARY_DIR}/paper-patterns/$f.svg; done")
set_tests_properties(cli.paper-patterns PROPERTIES PASS_REGULAR_EXPRESSION "index.html\n16\n16\n16")

# Finishing options on a solidified urn: base.fuse (base pieces in the core) and
# finish.guide_lines (grooves), checked on the core STLs against a plain core.
add_test(NAME e2e.finishing-fuse-and-guide-lines
         COMMAND bash ${CLI}/e2e_finishing.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-finishing)
set_tests_properties(e2e.finishing-fuse-and-guide-lines PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The real-scan corpus (tests/corpus/corpus.json), its small scans: each marked "puzzle" must
# build with the defaults, pass verify and the independent STL checker; each marked "error"
# must fail within 10 s with one line. Alone: ctest -R scan_corpus (or -L scan_corpus).
add_test(NAME scan_corpus.small
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/scan-corpus/run.sh SMALL=1 CHECK=1 TIMEOUT=600
                 SHERD=${SHERD} WORK=${CMAKE_CURRENT_BINARY_DIR}/scan-corpus)
set_tests_properties(scan_corpus.small PROPERTIES TIMEOUT 2400 RUN_SERIAL TRUE LABELS scan_corpus)
add_test(NAME scan_corpus.checker COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/scripts/check_stls_test.py)
set_tests_properties(scan_corpus.checker PROPERTIES TIMEOUT 120 LABELS scan_corpus)

# Faults (issue 13): values out of their sane range or of the wrong kind on the command line,
# and two runs into one output folder.
sherd_cli_error(huge-height "mesh.height = 1000000000 must be > 0 mm and at most 3000 mm" ${SHERD} prepare ${CLI}/data/cube.json --height 1e9 -o ${CMAKE_CURRENT_BINARY_DIR}/out-huge-height)
sherd_cli_error(negative-seed "pattern.seed = -1 must be a whole number >= 0" ${SHERD} pattern ${CLI}/data/cube.json --seed=-1 -o ${CMAKE_CURRENT_BINARY_DIR}/out-negative-seed)
sherd_cli_error(huge-seed "pattern.seed = 1e\\+30 must be a whole number >= 0" ${SHERD} pattern ${CLI}/data/cube.json --seed 1e30 -o ${CMAKE_CURRENT_BINARY_DIR}/out-huge-seed)
add_test(NAME cli.faults.output-in-use COMMAND bash ${CLI}/run_lock.sh ${SHERD} ${CLI}/data/cube.json ${CMAKE_CURRENT_BINARY_DIR}/out-lock)
set_tests_properties(cli.error.huge-height cli.error.negative-seed cli.error.huge-seed cli.faults.output-in-use
                     PROPERTIES LABELS faults)
add_test(NAME cli.faults.resolved-seed-recorded COMMAND bash ${CLI}/resolved_seed.sh ${SHERD} ${CLI}/data/cube.json ${CMAKE_CURRENT_BINARY_DIR}/out-seed)
set_tests_properties(cli.faults.resolved-seed-recorded PROPERTIES LABELS faults)
# An output folder that cannot be made (here under /proc, as on a read-only mount): the input-error exit, one line.
sherd_cli_error(output-not-writable "cannot create the output folder /proc/sherd-no/out: .*choose another with -o" ${SHERD} pattern ${CLI}/data/cube.json -o /proc/sherd-no/out)
set_tests_properties(cli.error.output-not-writable PROPERTIES LABELS faults)
add_test(NAME cli.faults.stale-stl-fails-verify
         COMMAND bash ${CLI}/stale_stl.sh ${SHERD} ${PROJECT_SOURCE_DIR}/examples/saltdean-urn/puzzle.json ${CMAKE_CURRENT_BINARY_DIR}/out-stale)
set_tests_properties(cli.faults.stale-stl-fails-verify PROPERTIES LABELS faults)
add_test(NAME cli.faults.sigint-during-render
         COMMAND bash ${CLI}/interrupt.sh ${SHERD} ${PROJECT_SOURCE_DIR}/examples/saltdean-urn/puzzle.json ${CMAKE_CURRENT_BINARY_DIR}/out-sigint)
# Both build the demo configuration (the open urn solidified, its core in 8 sections): the
# interrupted one twice. Under load (five builds at once on 2 cores) that took 13 and 24 min.
set_tests_properties(cli.faults.sigint-during-render PROPERTIES LABELS faults)
set_tests_properties(cli.faults.stale-stl-fails-verify cli.faults.sigint-during-render
                     PROPERTIES TIMEOUT 2700 RUN_SERIAL TRUE)
# The print plan (issue 16): plates sliced by PrusaSlicer, totals that add up,
# every part on one plate, a moved output folder, piece 03 reprinted from it byte-identical,
# a bed too small (tests/cli/e2e_print.sh).
add_test(NAME e2e.print-plan-sliced
         COMMAND bash ${CLI}/e2e_print.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/e2e-print)
set_tests_properties(e2e.print-plan-sliced PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS print
                     PASS_REGULAR_EXPRESSION "print-ok.*print-ok.*reprint-ok.*ok: exit 2.*ok: exit 2")
sherd_cli_error(print-before-build "manifest.json is missing: run `sherd build` first"
                ${SHERD} print ${CLI}/data/cube.json -o ${CMAKE_CURRENT_BINARY_DIR}/out-print-none)
set_tests_properties(cli.error.print-before-build PROPERTIES LABELS print)
sherd_cli_error(print-bad-bed "print.bed = \\[250,210\\] must be \\[x, y, z\\] in mm"
                ${SHERD} print ${CLI}/data/cube.json --set "print.bed=[250,210]" -o ${CMAKE_CURRENT_BINARY_DIR}/out-print-bad-bed)
set_tests_properties(cli.error.print-bad-bed PROPERTIES LABELS print)
# sherd batch (issue 18): a collection here, Ctrl-C and the re-run that resumes it; and the
# same collection through a real one-node Slurm cluster (skipped, saying why, where it cannot
# start), whose index must match the local one. Alone: ctest -L batch.
add_test(NAME batch.local-interrupt-resume
         COMMAND bash ${CLI}/batch_local.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/batch-local)
add_test(NAME batch.slurm-one-node-matches-local
         COMMAND bash ${CLI}/batch_slurm.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/batch-slurm)
set_tests_properties(batch.local-interrupt-resume batch.slurm-one-node-matches-local
                     PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS batch)
set_tests_properties(batch.slurm-one-node-matches-local PROPERTIES SKIP_RETURN_CODE 77)
sherd_cli_error(batch-unknown-key "batch-typo/collection.json: unknown key \"variant\": use \"defaults\", \"variants\"" ${SHERD} batch ${CLI}/data/batch-typo)
sherd_cli_error(batch-no-folder "nope-collection: no such folder; a collection is a folder of scans" ${SHERD} batch ${CLI}/data/nope-collection)
set_tests_properties(cli.error.batch-unknown-key cli.error.batch-no-folder PROPERTIES LABELS batch)
# Faults after a good build (issue 13), each on a copy of one good output folder
# (cli.faults.good-build): failed, stopped and killed builds leave it intact; the
# README's hand edit of a shared point passes verify; the folder moved elsewhere
# renders byte-identical with its own Makefile; a reprint with another engine
# version (issue 16.4); a real full file system (a tmpfs, skipped where it cannot be mounted);
# a build with fewer pieces leaves none of the old; the printed make hint works as printed;
# signals stop every stage.
set(FAULT_GOOD ${CMAKE_CURRENT_BINARY_DIR}/faults-good)
add_test(NAME cli.faults.good-build
         COMMAND bash ${CLI}/fault_fixture.sh ${SHERD} ${PROJECT_SOURCE_DIR}/examples/saltdean-urn/puzzle.json ${FAULT_GOOD})
set_tests_properties(cli.faults.good-build PROPERTIES FIXTURES_SETUP fault_good TIMEOUT 900)
foreach(t failed_build hand_edit moved_make reprint_engine disk_full fewer_pieces make_hint stop_stages)
  string(REPLACE "_" "-" name ${t})
  add_test(NAME cli.faults.${name}
           COMMAND bash ${CLI}/${t}.sh ${SHERD} ${FAULT_GOOD} ${CMAKE_CURRENT_BINARY_DIR}/faults-${name})
  set_tests_properties(cli.faults.${name} PROPERTIES FIXTURES_REQUIRED fault_good TIMEOUT 900 LABELS faults)
endforeach()
set_tests_properties(cli.faults.good-build PROPERTIES LABELS faults)
set_tests_properties(cli.faults.disk-full PROPERTIES SKIP_RETURN_CODE 77)
# Real SIGINT and SIGTERM during prepare, search and plan of a 1 M-triangle urn (several builds of it).
set_tests_properties(cli.faults.stop-stages PROPERTIES TIMEOUT 2700 RUN_SERIAL TRUE)

# `make paper`'s page from a small results.json (the measurements take minutes: `make paper`).
add_test(NAME paper.page
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/scripts/paper_page_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/paper/make_paper.py ${CMAKE_CURRENT_BINARY_DIR}/paper-page)

# A figure whose box centre lies inside it but 14 mm from its surface (a body with a thin neck):
# the core there would have no room for magnets, so O moves inward and the default build passes
# the independent checker.
add_test(NAME e2e.thin-core-centre-moves-o
         COMMAND bash ${CLI}/thin_core_centre.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thin-core-centre ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.thin-core-centre-moves-o PROPERTIES PASS_REGULAR_EXPRESSION "thin-core-centre-ok" TIMEOUT 900 RUN_SERIAL TRUE)

# A model of separate parts (the spider of assimp-testmodels) whose box centre lies in a part
# that solidify drops: prepare moves O into the part it keeps, and the search finds a pattern;
# with O set outside the core, the lock verdict names --centre interior, not core.max_slope.
add_test(NAME cli.parts-centre-in-kept-part
         COMMAND bash ${CLI}/parts_centre.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/parts-centre ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.parts-centre-in-kept-part PROPERTIES PASS_REGULAR_EXPRESSION "parts-centre-ok" TIMEOUT 600)

# A scarecrow of 4 separate parts, its box centre outside them: grown for the size rule its pieces
# outgrow the default bed; the build says so in one line at 300 mm, without preparing again and
# with a few dozen exact checks (it used to grow and check for minutes).
add_test(NAME cli.stick-scarecrow-ends-at-the-first-height
         COMMAND bash ${CLI}/stick_scarecrow.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/stick-scarecrow ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.stick-scarecrow-ends-at-the-first-height PROPERTIES PASS_REGULAR_EXPRESSION "stick-scarecrow-ok" TIMEOUT 600)

# A rod 50 mm across: too small at a fixed 300 mm for pieces 50.8 mm across with magnets; one
# line says so and names a larger mesh.height, at which the search then finds a pattern.
add_test(NAME cli.thin-rod-names-a-larger-height
         COMMAND bash ${CLI}/thin_rod.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/thin-rod ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.thin-rod-names-a-larger-height PROPERTIES PASS_REGULAR_EXPRESSION "thin-rod-ok" TIMEOUT 600)

# A slim statuette on a print bed too small for its pieces: with mesh.height "auto" the build
# stops before it grows past the bed, in one line naming both numbers; with the height fixed
# the search stops at once.
add_test(NAME cli.bed-gate-stops-a-figure-too-long-for-the-bed
         COMMAND bash ${CLI}/bed_gate.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/bed-gate ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bed-gate-stops-a-figure-too-long-for-the-bed PROPERTIES PASS_REGULAR_EXPRESSION "bed-gate-ok" TIMEOUT 300)

# The bundled urn on a bed a little smaller than its largest piece: mesh.height "auto" lowers
# it to a height whose pieces fit; a fixed height stops on the bed's line.
add_test(NAME cli.bed-lowers-an-auto-height-whose-pieces-outgrow-it
         COMMAND bash ${CLI}/bed_lower.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/bed-lower ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bed-lowers-an-auto-height-whose-pieces-outgrow-it PROPERTIES PASS_REGULAR_EXPRESSION "bed-lower-ok" TIMEOUT 900)

# Slim figures (statuettes 60 mm across): too small at 300 mm even at 3 pieces. With the
# defaults (mesh.height "auto") the build says so, grows the height (keeping O at the interior
# point when it moved) and gives a puzzle that passes the independent checker; with
# --height 300 a sample of 3 pieces says so in one line at once and names the same height.
add_test(NAME cli.slim-figure-grows-to-a-height-that-works
         COMMAND bash ${CLI}/slim_figure.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/slim-figure ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.slim-figure-grows-to-a-height-that-works PROPERTIES PASS_REGULAR_EXPRESSION "slim-figure-ok" TIMEOUT 900)

# A bowl twice as wide as tall with the defaults: mesh.height "auto" lowers it before the first
# prepare to a height whose pieces fit print.bed, and the puzzle passes verify and the checker;
# a slim rod that no height fits both for the bed and the size rule stops in one line at once.
add_test(NAME cli.wide-bowl-lowered-before-the-search
         COMMAND bash ${CLI}/wide_bowl.sh ${SHERD} ${CMAKE_CURRENT_BINARY_DIR}/wide-bowl ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.wide-bowl-lowered-before-the-search PROPERTIES PASS_REGULAR_EXPRESSION "wide-bowl-ok" TIMEOUT 600)
