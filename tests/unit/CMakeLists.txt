if(NOT PENUMBRA_BUILD_TESTS)
  return()
endif()

# cmake --install produces a tree whose penumbra runs.
add_test(NAME install_tree_runs_version
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${PENUMBRA_TEST_SCRATCH_DIR}/install-prefix
          -DEXPECTED_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/InstallTreeRuns.cmake)
set_tests_properties(install_tree_runs_version PROPERTIES LABELS unit TIMEOUT 120)

# The desktop entry and AppStream metadata are valid (validators from desktop-file-utils and appstream).
find_program(DESKTOP_FILE_VALIDATE desktop-file-validate)
if(DESKTOP_FILE_VALIDATE)
  add_test(NAME packaging_desktop_file_valid COMMAND ${DESKTOP_FILE_VALIDATE} ${PROJECT_SOURCE_DIR}/packaging/penumbra.desktop)
  set_tests_properties(packaging_desktop_file_valid PROPERTIES LABELS unit)
endif()
find_program(APPSTREAMCLI appstreamcli)
if(APPSTREAMCLI)
  add_test(NAME packaging_metainfo_valid
    COMMAND ${APPSTREAMCLI} validate --no-net --pedantic ${PROJECT_SOURCE_DIR}/packaging/org.penumbra.Penumbra.metainfo.xml)
  set_tests_properties(packaging_metainfo_valid PROPERTIES LABELS unit)
endif()

# The sources follow .clang-format. Only the pinned version judges: others format differently.
find_program(CLANG_FORMAT_14 clang-format-14)
if(CLANG_FORMAT_14)
  add_test(NAME source_format
    COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT_14} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckFormat.cmake)
  set_tests_properties(source_format PROPERTIES LABELS unit)
endif()

# Every decision in docs/decisions.md says whether it is current or superseded.
add_test(NAME docs_decision_status
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/DecisionStatus.cmake)
set_tests_properties(docs_decision_status PROPERTIES LABELS unit)

# docs/architecture.md keeps up with the module folders.
add_test(NAME docs_architecture_lists_modules
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/ArchitectureListsModules.cmake)
set_tests_properties(docs_architecture_lists_modules PROPERTIES LABELS unit)

# The headless command line links no widget toolkit (and penumbra-cli runs its commands).
add_test(NAME cli_headless_links_no_qt_widgets
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:penumbra-cli> -P ${CMAKE_CURRENT_SOURCE_DIR}/HeadlessLinks.cmake)
set_tests_properties(cli_headless_links_no_qt_widgets PROPERTIES LABELS unit)

# The command line: --version, --help and synth, run as a user would.
add_test(NAME cli_version COMMAND penumbra --version)
set_tests_properties(cli_version PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "^penumbra ${PROJECT_VERSION}")
add_test(NAME cli_help_lists_readme_commands
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/ReadmeCommands.cmake)
set_tests_properties(cli_help_lists_readme_commands PROPERTIES LABELS unit)
add_test(NAME cli_synth COMMAND penumbra synth --size 40x36x64 --format float32 --seed 3 --snr 4
                                --out ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth --force)
set_tests_properties(cli_synth PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "3 true horizons")

# The HDF5 store as a reader without Penumbra sees it (h5py from Debian's python3-h5py).
find_program(PENUMBRA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli_import_store_reads_with_h5py
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DPYTHON=${PENUMBRA_SYSTEM_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/read_store_with_h5py.py
          -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/store-h5py -P ${CMAKE_CURRENT_SOURCE_DIR}/StoreWithH5py.cmake)
set_tests_properties(cli_import_store_reads_with_h5py PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "SKIP: ")

# render --stream: convergence and the brick budget, from the command's JSON.
add_test(NAME cli_render_stream
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/render-stream
          -P ${CMAKE_CURRENT_SOURCE_DIR}/RenderStreamCli.cmake)
set_tests_properties(cli_render_stream PROPERTIES LABELS unit TIMEOUT 300)

# penumbra_expect_exit(<test name> <exit code> <stderr regex> <command...>): the command must exit
# with exactly that code and print one matching line on stderr.
function(penumbra_expect_exit name code pattern)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${ARGN}" -DEXPECTED=${code} "-DSTDERR_MATCHES=${pattern}" -DONE_LINE=ON
            "-DGARBAGE=${PENUMBRA_TEST_SCRATCH_DIR}/garbage.sgy" -P ${CMAKE_CURRENT_SOURCE_DIR}/ExpectExit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()
set(GARBAGE ${PENUMBRA_TEST_SCRATCH_DIR}/garbage.sgy)

penumbra_expect_exit(cli_synth_bad_size 1 "^penumbra: synth: .*at least"
  $<TARGET_FILE:penumbra> synth --size 4 --out ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth-bad)

# SEG-Y commands on bad input: exit 1 with one line naming the file and the problem.
penumbra_expect_exit(cli_survey_info_missing_file 1 "^penumbra: survey-info: .*nope.sgy: file not found"
  $<TARGET_FILE:penumbra> survey-info ${PENUMBRA_TEST_SCRATCH_DIR}/nope.sgy --json)
penumbra_expect_exit(cli_survey_info_garbage 1 "^penumbra: survey-info: .*garbage.sgy: "
  $<TARGET_FILE:penumbra> survey-info ${GARBAGE})
penumbra_expect_exit(cli_import_garbage 1 "^penumbra: import: .*garbage.sgy: "
  $<TARGET_FILE:penumbra> import ${GARBAGE} --out ${PENUMBRA_TEST_SCRATCH_DIR}/garbage-import --quiet)
penumbra_expect_exit(cli_survey_info_bad_crs 1 "EPSG:999999"
  $<TARGET_FILE:penumbra> survey-info ${GARBAGE} --crs EPSG:999999)

# synth → SEG-Y → survey-info → import, as a user would.
add_test(NAME cli_synth_segy_import
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/cli-roundtrip
          -P ${CMAKE_CURRENT_SOURCE_DIR}/SynthImportRoundTrip.cmake)
set_tests_properties(cli_synth_segy_import PROPERTIES LABELS unit TIMEOUT 300)

# Always declared: without ../shared/data it skips loudly, and fails where the data is required.
add_test(NAME cli_survey_info_f3
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DFILE=${PENUMBRA_TEST_DATA_DIR}/f3.sgy
          -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckSurveyInfo.cmake)
set_tests_properties(cli_survey_info_f3 PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "SKIPPED: shared test data missing")

# synth → track → compare with the true horizon.
add_test(NAME cli_track_matches_truth
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/cli-track
          -P ${CMAKE_CURRENT_SOURCE_DIR}/TrackCli.cmake)
set_tests_properties(cli_track_matches_truth PROPERTIES LABELS unit TIMEOUT 300)
penumbra_expect_exit(cli_render_stream_needs_a_store 1 "^penumbra: render: .*cli-synth.*volume.pvol: is not an HDF5 store"
  $<TARGET_FILE:penumbra> render --volume ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth --stream
  --out ${PENUMBRA_TEST_SCRATCH_DIR}/stream-pvol.png)
penumbra_expect_exit(cli_track_missing_volume 1 "^penumbra: track: .*nowhere"
  $<TARGET_FILE:penumbra> track --volume ${PENUMBRA_TEST_SCRATCH_DIR}/nowhere --seed 1,1,10 --out ${PENUMBRA_TEST_SCRATCH_DIR}/t.txt)
penumbra_expect_exit(cli_track_bad_seed 1 "^penumbra: track: --seed takes IL,XL,Z"
  $<TARGET_FILE:penumbra> track --volume ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth --seed 1,1 --out ${PENUMBRA_TEST_SCRATCH_DIR}/t.txt)
penumbra_expect_exit(cli_track_bad_event 1 "^penumbra: track: unknown horizon event"
  $<TARGET_FILE:penumbra> track --volume ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth --seed 1,1,3 --event wiggle --out ${PENUMBRA_TEST_SCRATCH_DIR}/t.txt)
# dataset + horizon file → project.
add_test(NAME cli_new_project
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DDATASET=${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth
          -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/cli-new-project -P ${CMAKE_CURRENT_SOURCE_DIR}/NewProjectCli.cmake)
set_tests_properties(cli_new_project PROPERTIES LABELS unit)
penumbra_expect_exit(cli_new_project_bad_z_unit 1 "^penumbra: new-project: --horizon-z must be samples or survey"
  $<TARGET_FILE:penumbra> new-project --volume ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth
  --horizon ${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth/horizon_1.txt --horizon-z feet
  --out ${PENUMBRA_TEST_SCRATCH_DIR}/cli-new-project-bad/p.penumbra)
# Hostile input, one case a line in the script: FIFOs, 2³¹ traces, long traces, file-size limits,
# existing datasets, screenshot mode, racing writers.
add_test(NAME cli_hostile_input
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DDATASET=${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth
          -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/cli-hostile -P ${CMAKE_CURRENT_SOURCE_DIR}/HostileInput.cmake)
set_tests_properties(cli_hostile_input PROPERTIES LABELS unit TIMEOUT 600)
# NaN, infinities and garbage in every numeric option of every command (the table covers them all).
add_test(NAME cli_numeric_options_refuse_nan
  COMMAND ${CMAKE_COMMAND} -DPENUMBRA=$<TARGET_FILE:penumbra> -DDATASET=${PENUMBRA_TEST_SCRATCH_DIR}/cli-synth
          -DWORK=${PENUMBRA_TEST_SCRATCH_DIR}/cli-numeric -P ${CMAKE_CURRENT_SOURCE_DIR}/NumericOptions.cmake)
set_tests_properties(cli_numeric_options_refuse_nan PROPERTIES LABELS unit TIMEOUT 600)
set_tests_properties(cli_synth PROPERTIES FIXTURES_SETUP small_synth_dataset)
set_tests_properties(cli_track_bad_seed cli_track_bad_event cli_new_project cli_new_project_bad_z_unit
  cli_render_stream_needs_a_store
  cli_hostile_input cli_numeric_options_refuse_nan PROPERTIES FIXTURES_REQUIRED small_synth_dataset)
