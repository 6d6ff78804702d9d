# Runs `corniche-server --scene SCENE --clock fast --until-done --report REPORT --http 0` (its own
# DDS domain and instance) and checks its exit status and the acceptance fields of the report.
# Usage: cmake -DSERVER=.. -DSCENE=.. -DREPORT=.. -DDOMAIN=.. -DWORKDIR=.. [-DLZ_CSV=..]
#        [-DROBOT=FILE.yaml] [-DCONTROLLER=FILE.yaml] [-DEXTRA_ARGS=--wbc-period;5]
#        [-DEXPECT_WBC_PERIOD=N] [-DEXPECT_ELIMINATE_TORQUES=true|false]
#        -P until_done_report.cmake
# ROBOT and CONTROLLER are passed as --robot and --controller, EXTRA_ARGS as they are (a CMake
# list). EXPECT_WBC_PERIOD checks the report's controller.wbc_period_steps and that the QP ran
# once every N physics steps (wbc_cycles = ceil(ticks / N)); EXPECT_ELIMINATE_TORQUES checks
# controller.eliminate_torques.
# With LZ_CSV, the run also writes the Fig. 5 CSV (--lz-csv) and its rows are checked against the
# report: one row per physics step while a plan exists, up to the report's simulated time.
foreach(v SERVER SCENE REPORT DOMAIN WORKDIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "until_done_report.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE "${REPORT}")  # a stale report must not pass
set(extra "")
if(DEFINED ROBOT)
  list(APPEND extra --robot "${ROBOT}")
endif()
if(DEFINED CONTROLLER)
  list(APPEND extra --controller "${CONTROLLER}")
endif()
if(DEFINED EXTRA_ARGS)
  list(APPEND extra ${EXTRA_ARGS})
endif()
if(DEFINED LZ_CSV)
  file(REMOVE "${LZ_CSV}")
  list(APPEND extra --lz-csv "${LZ_CSV}")
endif()
execute_process(
  COMMAND "${SERVER}" --scene "${SCENE}" --clock fast --until-done --report "${REPORT}" --http 0
          --domain "${DOMAIN}" --instance "until_done${DOMAIN}" ${extra}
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
# the configuration the run used, as the report records it
if(DEFINED EXPECT_WBC_PERIOD)
  string(JSON period GET "${json}" controller wbc_period_steps)
  if(NOT period EQUAL EXPECT_WBC_PERIOD)
    string(APPEND failures "controller.wbc_period_steps is ${period}, expected ${EXPECT_WBC_PERIOD}\n")
  endif()
  string(JSON ticks GET "${json}" ticks)
  string(JSON cycles GET "${json}" wbc_cycles)
  math(EXPR want_cycles "(${ticks} + ${EXPECT_WBC_PERIOD} - 1) / ${EXPECT_WBC_PERIOD}")
  if(NOT cycles EQUAL want_cycles)
    string(APPEND failures
      "wbc_cycles is ${cycles} for ${ticks} ticks, expected ${want_cycles} (one QP every ${EXPECT_WBC_PERIOD} steps)\n")
  endif()
endif()
if(DEFINED EXPECT_ELIMINATE_TORQUES)
  string(JSON elim GET "${json}" controller eliminate_torques)  # ON / OFF
  if((elim AND NOT EXPECT_ELIMINATE_TORQUES) OR (NOT elim AND EXPECT_ELIMINATE_TORQUES))
    string(APPEND failures "controller.eliminate_torques is ${elim}, expected ${EXPECT_ELIMINATE_TORQUES}\n")
  endif()
endif()
if(DEFINED LZ_CSV)
  file(STRINGS "${LZ_CSV}" rows)
  list(LENGTH rows n)
  list(GET rows 0 header)
  if(NOT header STREQUAL "t,lz_dot_wholebody,lz_dot_preview,stance,held")
    string(APPEND failures "${LZ_CSV}: header is '${header}'\n")
  endif()
  math(EXPR data_rows "${n} - 1")
  list(GET rows -1 last)
  string(REPLACE "," ";" last "${last}")
  list(GET last 0 t_last)
  # every 1 ms step from the first plan (at most one preview period, 0.1 s, in) to the last step
  string(JSON ticks GET "${json}" ticks)
  math(EXPR min_rows "${ticks} - 100")
  if(data_rows LESS min_rows)
    string(APPEND failures "${LZ_CSV}: ${data_rows} rows for ${ticks} steps\n")
  endif()
  string(REGEX REPLACE "^0*([0-9]*)\\.([0-9][0-9][0-9])$" "\\1\\2" last_step "${t_last}")
  if(NOT last_step EQUAL ticks)
    string(APPEND failures "${LZ_CSV}: last row at t ${t_last} s, the run had ${ticks} steps\n")
  endif()
endif()
if(failures)
  message(FATAL_ERROR "report ${REPORT}:\n${failures}")
endif()
