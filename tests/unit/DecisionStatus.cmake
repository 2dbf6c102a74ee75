# ctest docs_decision_status: every decision in docs/decisions.md (a top-level "- " item) begins
# with its status, *Current.* or *Superseded* (with what replaced it), so that superseded ones
# are marked and can be found.
#   cmake -DSOURCE=<source dir> -P DecisionStatus.cmake
cmake_minimum_required(VERSION 3.25)
file(STRINGS "${SOURCE}/docs/decisions.md" items REGEX "^- ")
set(missing "")
set(current 0)
set(superseded 0)
foreach(item IN LISTS items)
  if(item MATCHES "^- \\*Current\\.\\* ")
    math(EXPR current "${current} + 1")
  elseif(item MATCHES "^- \\*Superseded\\* by ")
    math(EXPR superseded "${superseded} + 1")
  else()
    string(SUBSTRING "${item}" 0 80 start)
    list(APPEND missing "${start}")
  endif()
endforeach()
if(missing)
  string(REPLACE ";" "\n  " missing "${missing}")
  message(FATAL_ERROR "decisions without a status (*Current.* or *Superseded* by …):\n  ${missing}")
endif()
message(STATUS "${current} current and ${superseded} superseded decisions")
