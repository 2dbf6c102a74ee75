# Every numeric option of every command refuses NaN, infinity and trailing garbage with exit
# status 1 and one line naming the option (NaN once crashed render and
# gave silently wrong images). The table must cover every option that takes a value: an option in
# a command's --help that is in neither list below fails the test, so a new option is classified
# when it is added.
# Usage: cmake -DPENUMBRA=... -DDATASET=<a synth dataset> -DWORK=dir -P NumericOptions.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# Options whose value is no number.
set(textOptions crs endian out format type compression segy segy-endian segy-sorting volume project tf shading quality
    backend event horizon horizon-z screenshot light-frame kind base grid)

# command|option|value (@ is the hostile value)|the other arguments the command needs (spaced)
set(cases
  "synth|size|@|--out ${WORK}/synth"
  "synth|seed|@|--out ${WORK}/synth"
  "synth|snr|@|--out ${WORK}/synth"
  "synth|frequency|@|--out ${WORK}/synth"
  "synth|segy-format|@|--out ${WORK}/synth --segy ${WORK}/s.sgy"
  "synth|brick-size|@|--out ${WORK}/synth --format hdf5")
foreach(option iline-byte xline-byte cdpx-byte cdpy-byte scalar-byte)
  list(APPEND cases "survey-info|${option}|@|${WORK}/none.sgy")
  list(APPEND cases "import|${option}|@|${WORK}/none.sgy --out ${WORK}/imported")
endforeach()
list(APPEND cases "import|clip-percentile|@|${WORK}/none.sgy --out ${WORK}/imported")
list(APPEND cases "import|brick-size|@|${WORK}/none.sgy --out ${WORK}/imported --format hdf5")
list(APPEND cases "convert|brick-size|@|${DATASET} --out ${WORK}/converted")
foreach(option demo-size width height step occlusion-interval cone-angle absorption ambient
               vertical-scale downsample repeat brick-budget device-brick-budget)
  list(APPEND cases "render|${option}|@|--demo --out ${WORK}/r.png")
endforeach()
list(APPEND cases "render|light-azimuth|@|--demo --out ${WORK}/r.png")
list(APPEND cases "render|light-elevation|@|--demo --light-azimuth 30 --out ${WORK}/r.png")
foreach(value "@,40,1" "120,@,1" "120,40,@")
  list(APPEND cases "render|camera|${value}|--demo --out ${WORK}/r.png")
endforeach()
foreach(option window threshold amplitude correlation-window stages fill)
  list(APPEND cases "track|${option}|@|--volume ${DATASET} --seed 1,1,3 --out ${WORK}/t.txt")
endforeach()
foreach(value "@,1,3" "1,@,3" "1,1,@")
  list(APPEND cases "track|seed|${value}|--volume ${DATASET} --out ${WORK}/t.txt")
endforeach()
list(APPEND cases "grid|spacing|@|--volume ${DATASET} --horizon ${DATASET}/horizon_1.txt --out ${WORK}/g.zmap")
foreach(option window threads)
  list(APPEND cases "attribute|${option}|@|--volume ${DATASET} --kind rms --out ${WORK}/a")
endforeach()
list(APPEND cases "new-project|absorption|@|--volume ${DATASET} --out ${WORK}/p/p.penumbra")
foreach(value "@,1,1" "1,@,1" "1,1,@")
  list(APPEND cases "new-project|slices|${value}|--volume ${DATASET} --out ${WORK}/p/p.penumbra")
endforeach()
# The workspace's own option: it needs a display to run (scripts/test has Xvfb).
list(APPEND cases "gui|demo-size|@|--screenshot ${WORK}/shot.png")
list(APPEND cases "gui|gpu-brick-budget|@|--screenshot ${WORK}/shot.png")
if(NOT DEFINED ENV{DISPLAY})
  message(WARNING "no DISPLAY: the workspace's --demo-size and --gpu-brick-budget are not tried")
endif()

# Completeness: each command's value options are numeric cases or text options.
foreach(command synth survey-info import convert render track new-project attribute grid gui)
  if(command STREQUAL "gui")
    execute_process(COMMAND "${PENUMBRA}" --help OUTPUT_VARIABLE help)
  else()
    execute_process(COMMAND "${PENUMBRA}" ${command} --help OUTPUT_VARIABLE help)
  endif()
  string(REGEX MATCHALL "\n +--[a-z0-9-]+ <" withValue "${help}")
  foreach(match IN LISTS withValue)
    string(REGEX REPLACE "\n +--([a-z0-9-]+) <" "\\1" option "${match}")
    if(option IN_LIST textOptions)
      continue()
    endif()
    set(covered FALSE)
    foreach(case IN LISTS cases)
      if(case MATCHES "^${command}\\|${option}\\|")
        set(covered TRUE)
      endif()
    endforeach()
    if(NOT covered)
      message(SEND_ERROR "${command} --${option} takes a value but is in neither table")
    endif()
  endforeach()
endforeach()

set(runs 0)
foreach(case IN LISTS cases)
  string(REPLACE "|" ";" fields "${case}")
  list(LENGTH fields count)
  if(NOT count EQUAL 4)
    message(FATAL_ERROR "bad table row '${case}'")
  endif()
  list(GET fields 0 command)
  list(GET fields 1 option)
  list(GET fields 2 template)
  list(GET fields 3 restText)
  separate_arguments(rest UNIX_COMMAND "${restText}")
  if(command STREQUAL "gui" AND NOT DEFINED ENV{DISPLAY})
    continue()
  endif()
  foreach(hostile nan inf 12abc)
    string(REPLACE "@" "${hostile}" value "${template}")
    if(command STREQUAL "gui")
      set(commandLine "${PENUMBRA}" ${rest} "--${option}=${value}")
    else()
      set(commandLine "${PENUMBRA}" ${command} ${rest} "--${option}=${value}")
    endif()
    execute_process(COMMAND ${commandLine} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                    TIMEOUT 60)
    string(STRIP "${err}" err)
    string(FIND "${err}" "\n" newline)
    if(command STREQUAL "gui")  # Qt may add its own warnings (XDG_RUNTIME_DIR) on a display
      set(newline -1)
    endif()
    if(NOT rc STREQUAL "1" OR NOT err MATCHES "--${option}" OR NOT newline EQUAL -1)
      message(SEND_ERROR "${command} --${option}=${value}: exit status '${rc}' (expected 1), "
                         "stderr: ${err}")
    endif()
    math(EXPR runs "${runs} + 1")
  endforeach()
endforeach()
message(STATUS "${runs} hostile values refused")
