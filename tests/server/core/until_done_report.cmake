# Runs `corniche-server --scene SCENE --clock fast --until-done --report REPORT --http 0` (its own
# DDS domain and instance) and checks its exit status and the acceptance fields of the report.
# Usage: cmake -DSERVER=.. -DSCENE=.. -DREPORT=.. -DDOMAIN=.. -DWORKDIR=.. -P until_done_report.cmake
foreach(v SERVER SCENE REPORT DOMAIN WORKDIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "until_done_report.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE "${REPORT}")  # a stale report must not pass
execute_process(
  COMMAND "${SERVER}" --scene "${SCENE}" --clock fast --until-done --report "${REPORT}" --http 0
          --domain "${DOMAIN}" --instance "until_done${DOMAIN}"
  WORKING_DIRECTORY "${WORKDIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "corniche-server exited with '${rc}'\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT EXISTS "${REPORT}")
  message(FATAL_ERROR "corniche-server exited 0 but wrote no report ${REPORT}\n${out}${err}")
endif()
file(READ "${REPORT}" json)
message(STATUS "report ${REPORT}:\n${json}")

set(failures "")
string(JSON completed GET "${json}" completed)
if(NOT completed)
  string(APPEND failures "completed is ${completed}, expected true\n")
endif()
string(JSON fell GET "${json}" fell)
if(fell)
  string(APPEND failures "fell is ${fell}, expected false\n")
endif()
# Acceptance thresholds of the closed-loop runs (tests/closed_loop/standing_test.cpp).
foreach(pair "com_rms_m;0.02" "friction_violation_ratio;0.01")
  list(GET pair 0 key)
  list(GET pair 1 limit)
  string(JSON value GET "${json}" ${key})
  if(NOT value LESS_EQUAL limit)
    string(APPEND failures "${key} is ${value}, expected <= ${limit}\n")
  endif()
endforeach()
# the figures the controller reports must be there and positive (a walk ran the QP and replans)
foreach(key sim_time_s wbc_ms_median wbc_ms_p99 preview_ms_median realtime_factor)
  string(JSON value GET "${json}" ${key})
  if(NOT value GREATER 0)
    string(APPEND failures "${key} is ${value}, expected > 0\n")
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "report ${REPORT}:\n${failures}")
endif()
