# The command line against hostile input, one case a line: FIFOs, folders, a file of more than 2³¹
# traces, long traces, a file-size limit (as a full disk), an existing dataset, a corrupt project
# in screenshot mode, and two new-project runs racing for one file. Every case ends within its
# time limit (a hang fails it) with exactly the expected exit status (a crash ends by a signal and
# never passes) and the expected message.
# Usage: cmake -DPENUMBRA=... -DDATASET=<a synth dataset> -DWORK=dir -P HostileInput.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(failures "")

# expect(<name> <exit code> <regex on stdout+stderr> <command...>)
function(expect name code pattern)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 60)
  if(NOT "${rc}" STREQUAL "${code}")
    set(problem "exit status '${rc}', expected ${code}")
  elseif(NOT "${out}${err}" MATCHES "${pattern}")
    set(problem "output does not match '${pattern}'")
  endif()
  if(problem)
    message(SEND_ERROR "${name}: ${problem}\n  command: ${ARGN}\n  stdout: ${out}\n  stderr: ${err}")
  else()
    message(STATUS "ok  ${name}")
  endif()
endfunction()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "set-up step failed (${rc}): ${ARGN}\n${out}${err}")
  endif()
endfunction()

# Set-up: a FIFO, datasets whose volume.pvol or survey.json is a FIFO, a sparse SEG-Y claiming
# 3·10⁹ traces, a SEG-Y of 40000-sample traces, a corrupt project.
run(mkfifo "${WORK}/pipe.sgy")
foreach(part volume.pvol survey.json)
  file(COPY "${DATASET}/" DESTINATION "${WORK}/fifo-${part}")
  file(REMOVE "${WORK}/fifo-${part}/${part}")
  run(mkfifo "${WORK}/fifo-${part}/${part}")
endforeach()
run("${PENUMBRA}" synth --size 8x8x40000 --out "${WORK}/long" --segy "${WORK}/long.sgy")
run("${PENUMBRA}" synth --size 12x10x40 --out "${WORK}/small" --segy "${WORK}/small.sgy")
file(COPY_FILE "${WORK}/small.sgy" "${WORK}/huge.sgy")
math(EXPR hugeBytes "3600 + (240 + 4 * 40) * 3000000000")
run(truncate -s ${hugeBytes} "${WORK}/huge.sgy")
file(WRITE "${WORK}/corrupt.penumbra" "{\"schema_version\": 2, \"survey\": ")

set(P "${PENUMBRA}")
# render --project: a project's saved view, or a message naming what is wrong with it.
run(${P} new-project --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt" --out "${WORK}/view/p.penumbra")
expect(render-project 0 "\"shading\":\"do\"" ${P} render --project "${WORK}/view/p.penumbra" --out "${WORK}/view.png" --width 64 --height 48 --stats)
expect(render-project-corrupt 1 "corrupt.penumbra: corrupt project manifest" ${P} render --project "${WORK}/corrupt.penumbra" --out "${WORK}/x.png")
expect(render-project-fifo 1 "pipe.sgy: is a FIFO" ${P} render --project "${WORK}/pipe.sgy" --out "${WORK}/x.png")
expect(render-project-missing 1 "nothing.penumbra: project file not found" ${P} render --project "${WORK}/nothing.penumbra" --out "${WORK}/x.png")
# attribute: a dataset in, a dataset out, or a message naming what is wrong.
expect(attribute-kind 1 "--kind must be envelope, phase, frequency, cosphase, rms or semblance, not 'coherence'" ${P} attribute --volume "${DATASET}" --kind coherence --out "${WORK}/a")
expect(attribute-window-kind 1 "--window applies to rms and semblance, not envelope" ${P} attribute --volume "${DATASET}" --kind envelope --window 3 --out "${WORK}/a")
expect(attribute-fifo 1 "pipe.sgy: is a FIFO" ${P} attribute --volume "${WORK}/pipe.sgy" --kind rms --out "${WORK}/a")
expect(attribute-fifo-volume 1 "volume.pvol: is a FIFO" ${P} attribute --volume "${WORK}/fifo-volume.pvol" --kind rms --out "${WORK}/a")
expect(attribute-onto-input 1 "is the attribute's input; choose a new folder" ${P} attribute --volume "${DATASET}" --kind rms --out "${DATASET}" --force)
expect(attribute-existing 1 "already holds a dataset; not replaced \\(use --force to replace it\\)" ${P} attribute --volume "${DATASET}" --kind rms --out "${WORK}/small")
expect(attribute-semblance 0 "wrote Semblance of" ${P} attribute --volume "${DATASET}" --kind semblance --window 2 --out "${WORK}/semblance" --quiet)
# grid: ZMAP+/CPS-3 exchange, or a message naming the file.
file(WRITE "${WORK}/short.zmap" "@G, GRID, 5\n 15, 1.0E+30, , 7, 1\n 2, 2, 0, 1, 0, 1\n 0.0, 0.0, 0.0\n@\n1 2 3\n")
expect(grid-short 1 "short.zmap: holds 3 grid values; its header says 2 × 2" ${P} grid --volume "${DATASET}" --grid "${WORK}/short.zmap" --out "${WORK}/h.txt")
expect(grid-fifo 1 "pipe.sgy: is a FIFO" ${P} grid --volume "${DATASET}" --grid "${WORK}/pipe.sgy" --format cps3 --out "${WORK}/h.txt")
expect(grid-format 1 "give --format zmap or cps3" ${P} grid --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt" --out "${WORK}/g.txt")
expect(grid-roundtrip 0 "wrote .*g.zmap \\(zmap" ${P} grid --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt" --out "${WORK}/g.zmap")
expect(grid-back 0 "traces defined" ${P} grid --volume "${DATASET}" --grid "${WORK}/g.zmap" --out "${WORK}/back.txt")
expect(render-project-view-option 1 "--camera cannot be given with --project" ${P} render --project "${WORK}/view/p.penumbra" --camera 1,2,3 --out "${WORK}/x.png")
expect(render-project-light 1 "--light-azimuth cannot be given with --project" ${P} render --project "${WORK}/view/p.penumbra" --light-azimuth 30 --out "${WORK}/x.png")
expect(render-light-frame 1 "--light-frame must be survey or view" ${P} render --volume "${DATASET}" --light-azimuth 30 --light-frame sun --out "${WORK}/x.png")
expect(render-light-elevation-alone 1 "--light-elevation and --light-frame need --light-azimuth" ${P} render --volume "${DATASET}" --light-elevation 30 --out "${WORK}/x.png")
expect(render-light-range 1 "--light-elevation must be a number in \\[-90, 90\\]" ${P} render --volume "${DATASET}" --light-azimuth 30 --light-elevation 95 --out "${WORK}/x.png")
expect(render-light-behind 0 "the light is 150° off the view axis.*\\(behind the volume\\): using 55° instead" ${P} render --volume "${DATASET}" --light-frame view --light-azimuth 150 --light-elevation 0 --width 48 --height 32 --backend cpu --out "${WORK}/behind.png")
expect(render-project-and-volume 1 "give exactly one of --volume" ${P} render --project "${WORK}/view/p.penumbra" --volume "${DATASET}" --out "${WORK}/x.png")
file(READ "${WORK}/view/p.penumbra" manifest)
string(REGEX REPLACE "\"path\": \"[^\"]*\"" "\"path\": \"/nowhere/volume.pvol\"" manifest "${manifest}")
file(WRITE "${WORK}/view/lost.penumbra" "${manifest}")
expect(render-project-lost-volume 1 "/nowhere/volume.pvol" ${P} render --project "${WORK}/view/lost.penumbra" --out "${WORK}/x.png")
expect(survey-info-fifo 1 "pipe.sgy: is a FIFO \\(named pipe\\), not a regular file" ${P} survey-info "${WORK}/pipe.sgy")
expect(import-fifo 1 "pipe.sgy: is a FIFO" ${P} import "${WORK}/pipe.sgy" --out "${WORK}/from-fifo" --quiet)
expect(survey-info-folder 1 "${WORK}: is a folder, not a file" ${P} survey-info "${WORK}")
expect(render-fifo-volume 1 "volume.pvol: is a FIFO" ${P} render --volume "${WORK}/fifo-volume.pvol" --out "${WORK}/x.png")
expect(render-fifo-survey 1 "survey.json: is a FIFO" ${P} render --volume "${WORK}/fifo-survey.json" --out "${WORK}/x.png")
expect(track-fifo-volume 1 "volume.pvol: is a FIFO" ${P} track --volume "${WORK}/fifo-volume.pvol" --seed 1,1,3 --out "${WORK}/t.txt")
expect(survey-info-2g-traces 1 "huge.sgy: .*more than the 2147483647" ${P} survey-info "${WORK}/huge.sgy")
expect(survey-info-40000-samples 0 "samples +40000 at" ${P} survey-info "${WORK}/long.sgy")
expect(import-40000-samples 0 "imported .*40000 samples" ${P} import "${WORK}/long.sgy" --out "${WORK}/long-imported" --quiet)
expect(missing-arguments 1 "track: --volume DIR" ${P} track)

# An existing dataset is replaced only with --force; a folder of other files never.
expect(synth-over-dataset 1 "already holds a dataset; not replaced \\(use --force" ${P} synth --size 12x10x40 --out "${WORK}/small")
expect(import-over-dataset 1 "already holds a dataset; not replaced \\(use --force" ${P} import "${WORK}/long.sgy" --out "${WORK}/small" --quiet)
file(WRITE "${WORK}/notes/notes.txt" "mine")
expect(import-into-other-files 1 "notes: holds files that are not part of a Penumbra dataset \\(notes.txt\\)" ${P} import "${WORK}/small.sgy" --out "${WORK}/notes" --force --quiet)

# A file-size limit (ulimit -f, in 512-byte blocks) fails like a full disk: the old image and the
# old dataset stay as they were.
run(${P} render --volume "${WORK}/small" --out "${WORK}/good.png" --width 320 --height 240)
file(COPY_FILE "${WORK}/good.png" "${WORK}/good-before.png")
expect(render-file-size-limit 1 "good.png: .*File too large" sh -c "ulimit -f 4 && exec \"$0\" render --volume \"$1\" --out \"$2\" --width 1200 --height 900" ${P} "${WORK}/small" "${WORK}/good.png")
expect(render-old-image-kept 0 "" ${CMAKE_COMMAND} -E compare_files "${WORK}/good.png" "${WORK}/good-before.png")
expect(import-file-size-limit 1 "File too large" sh -c "ulimit -f 200 && exec \"$0\" import \"$1\" --out \"$2\" --force --quiet" ${P} "${WORK}/long.sgy" "${WORK}/small")
# Issue "Daily-use defects" 3.9: an uncompressed HDF5 store reserves its space before computing
# a voxel, so a full disk (here a file-size limit) is said at once, with the size it needs.
expect(synth-hdf5-reserves-first 1 "cannot reserve the [0-9]+ MiB its voxels need: File too large" sh -c "ulimit -f 2000 && exec \"$0\" synth --size 160 --format hdf5 --out \"$1\"" ${P} "${WORK}/reserved")
expect(import-old-dataset-kept 0 "\"volume\":\\[12,10,40\\]" ${P} render --volume "${WORK}/small" --out "${WORK}/again.png" --width 64 --height 48 --stats)

# Issue "Daily-use defects" 3.9: output that cannot be written fails the command, and an unknown
# option names its command, once.
expect(survey-info-dev-full 1 "survey-info: cannot write standard output: No space left on device" sh -c "exec \"$0\" survey-info --json \"$1\" > /dev/full" ${P} "${WORK}/small.sgy")
file(COPY_FILE "${WORK}/small.sgy" "${WORK}/cut.sgy")
file(SIZE "${WORK}/small.sgy" smallBytes)
math(EXPR cutBytes "${smallBytes} - 100")
run(truncate -s ${cutBytes} "${WORK}/cut.sgy")
expect(survey-info-headers-of-a-damaged-file 1 "\"error\": \".*truncated.*\"text_header\"|\"binary_header\".*\"error\"" ${P} survey-info --json --headers "${WORK}/cut.sgy")
expect(unknown-option-names-its-command 1 "^penumbra import: Unknown option 'bogus'" ${P} import --bogus)
expect(no-doubled-command 1 "^penumbra: import: give exactly one SEG-Y file" ${P} import)

# Screenshot mode is unattended: a corrupt project is an error on stderr and exit 1, not a dialog
# that nobody closes. It needs a display (ctest runs under xvfb-run in scripts/test).
if(DEFINED ENV{DISPLAY})
  expect(screenshot-corrupt-project 1 "corrupt.penumbra" ${P} "${WORK}/corrupt.penumbra" --screenshot "${WORK}/shot.png")
  # A crashed session's recovery file survives a screenshot of its project, byte for byte
  # (issue "Daily-use defects" 3.1: it was answered No, taken as Discard, and unlinked).
  run(${P} new-project --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt" --out "${WORK}/kept/p.penumbra")
  file(READ "${WORK}/kept/p.penumbra" manifest)
  string(REPLACE "\"absorption\": 1.0" "\"absorption\": 0.5" recovery "${manifest}")
  file(WRITE "${WORK}/kept/.p.penumbra.recovery" "${recovery}")
  file(SHA256 "${WORK}/kept/.p.penumbra.recovery" before)
  expect(screenshot-keeps-recovery 0 "did not close p.penumbra cleanly" ${P} "${WORK}/kept/p.penumbra" --screenshot "${WORK}/kept.png")
  if(NOT EXISTS "${WORK}/kept/.p.penumbra.recovery")
    message(SEND_ERROR "screenshot-keeps-recovery: the recovery file was removed")
  else()
    file(SHA256 "${WORK}/kept/.p.penumbra.recovery" after)
    if(NOT before STREQUAL after)
      message(SEND_ERROR "screenshot-keeps-recovery: the recovery file changed")
    endif()
  endif()
else()
  message(WARNING "no DISPLAY: the screenshot case did not run")
endif()

# Two new-project runs to one file, 30 times: each time exactly one writes it, and its manifest
# names only files that exist. execute_process runs its commands as a pipeline, so each one's
# standard output goes to /dev/null: piped into the other, the winner's "wrote …" line met a
# closed pipe whenever the loser had already exited, and SIGPIPE ended the winner (after it had
# written the project).
set(quiet sh -c "exec \"$0\" \"$@\" > /dev/null")
foreach(round RANGE 1 30)
  set(out "${WORK}/race-${round}/p.penumbra")
  execute_process(
    COMMAND ${quiet} ${P} new-project --volume "${DATASET}" --horizon "${DATASET}/horizon_1.txt" --out "${out}"
    COMMAND ${quiet} ${P} new-project --volume "${DATASET}" --horizon "${DATASET}/horizon_2.txt" --out "${out}"
    RESULTS_VARIABLE codes OUTPUT_QUIET ERROR_VARIABLE err TIMEOUT 60)
  set(statuses "${codes}")
  list(FILTER codes INCLUDE REGEX "^0$")
  list(LENGTH codes winners)
  file(READ "${out}" json)
  string(JSON gridFile GET "${json}" horizons 0 grid file)
  if(NOT winners EQUAL 1 OR NOT EXISTS "${WORK}/race-${round}/${gridFile}")
    message(SEND_ERROR "new-project race ${round}: ${winners} runs succeeded (expected 1; exit statuses ${statuses}); grid ${gridFile}\n${err}")
  endif()
endforeach()
message(STATUS "ok  new-project-race (30 rounds)")
