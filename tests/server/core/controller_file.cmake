# corniche-server's --controller FILE.yaml and --print-controller-config as a user meets them:
# the printed configuration, read back with --controller, prints the same; a bad file, a missing
# file or a flag that breaks the file's configuration exits 2 with file, key and reason; a journal
# of a run with a controller file replays to the same final state without the file (the journal
# records the configuration), and that state differs from the defaults' (so the check is real);
# a torque-mode journal replays in torque mode.
# Usage: cmake -DSERVER=.. -DDOMAIN=.. -DWORKDIR=.. -DOUT=<scratch dir> -P controller_file.cmake
foreach(v SERVER DOMAIN WORKDIR OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "controller_file.cmake: -D${v}=... is required")
  endif()
endforeach()
file(MAKE_DIRECTORY "${OUT}")
set(net --http 0 --domain "${DOMAIN}" --instance "controller_file${DOMAIN}")
set(failures "")

# run(<name> args...): sets <name>_rc, <name>_out, <name>_err
macro(run name)
  execute_process(COMMAND "${SERVER}" ${ARGN} WORKING_DIRECTORY "${WORKDIR}"
    RESULT_VARIABLE ${name}_rc OUTPUT_VARIABLE ${name}_out ERROR_VARIABLE ${name}_err)
endmacro()

# expect_error(<name> <text> args...): exit status 2 and <text> in stderr
function(expect_error name text)
  run(r ${ARGN})
  string(FIND "${r_err}" "${text}" at)
  if(NOT r_rc EQUAL 2 OR at EQUAL -1)
    set(failures "${failures}${name}: exit '${r_rc}', stderr '${r_err}', expected 2 and '${text}'\n"
        PARENT_SCOPE)
  endif()
endfunction()

# 1. the printed configuration parses back to itself (first line: the layers, which differ)
run(p1 --print-controller-config)
file(WRITE "${OUT}/printed.yaml" "${p1_out}")
run(p2 --controller "${OUT}/printed.yaml" --print-controller-config)
# (string(REGEX REPLACE "^...") would strip every line: CMake re-anchors ^ after each match)
function(after_first_line text out)
  string(FIND "${text}" "\n" nl)
  math(EXPR nl "${nl} + 1")
  string(SUBSTRING "${text}" ${nl} -1 rest)
  set(${out} "${rest}" PARENT_SCOPE)
endfunction()
after_first_line("${p1_out}" body1)
after_first_line("${p2_out}" body2)
if(NOT p1_rc EQUAL 0 OR NOT p2_rc EQUAL 0 OR NOT body1 STREQUAL body2 OR body1 STREQUAL "")
  string(APPEND failures "print: exit ${p1_rc}/${p2_rc}, the printed file read back prints "
         "differently:\n${p1_out}\n---\n${p2_out}\n${p2_err}\n")
endif()
string(FIND "${p2_out}" "layers defaults < file ${OUT}/printed.yaml" at)
if(at EQUAL -1)
  string(APPEND failures "print: the layers line does not name the file:\n${p2_out}\n")
endif()

# 2. errors: exit 2 with file, key path and reason
file(WRITE "${OUT}/unknown_key.yaml" "weights:\n  com_xy: 100\n  momentum_x: 1\n")
expect_error(unknown_key "unknown_key.yaml: weights.momentum_x: unknown key (line 3)"
             --controller "${OUT}/unknown_key.yaml" --scene flat --clock fast --until-done ${net})
file(WRITE "${OUT}/negative_gain.yaml" "gains:\n  com_kp: -1\n")
expect_error(negative_gain "negative_gain.yaml: gains.com_kp: must be in [0, inf) (got '-1')"
             --controller "${OUT}/negative_gain.yaml" --scene flat --clock fast ${net})
file(WRITE "${OUT}/not_integer.yaml" "wbc_period_steps: 2.5\n")
expect_error(not_integer "not_integer.yaml: wbc_period_steps: expected an integer, got '2.5'"
             --controller "${OUT}/not_integer.yaml" --print-controller-config)
expect_error(missing_file "no such controller file"
             --controller "${OUT}/does_not_exist.yaml" --scene flat ${net})
file(WRITE "${OUT}/short_preview.yaml" "wbc_period_steps: 1\npreview_period_steps: 4\n")
expect_error(flag_over_file "--wbc-period: wbc_period_steps: must be <= preview_period_steps"
             --controller "${OUT}/short_preview.yaml" --wbc-period 5 --print-controller-config)

# 3. a journal replays with its recorded configuration
set(journal "${OUT}/fast.journal")
file(REMOVE "${journal}")
# (a period no default has had: the recorded run must differ from a default run)
file(WRITE "${OUT}/record.yaml" "wbc_period_steps: 3\n")
run(rec --controller "${OUT}/record.yaml" --scene flat --clock fast --duration 0.5
    --journal "${journal}" ${net})
run(def --scene flat --clock fast --duration 0.5 ${net})
run(rep --replay "${journal}" ${net})
string(REGEX MATCH "hash ([0-9a-f]+)" m "${rec_err}${rec_out}")
set(rec_hash "${CMAKE_MATCH_1}")
string(REGEX MATCH "hash ([0-9a-f]+)" m "${def_err}${def_out}")
set(def_hash "${CMAKE_MATCH_1}")
if(NOT rec_rc EQUAL 0 OR NOT def_rc EQUAL 0 OR rec_hash STREQUAL "" OR rec_hash STREQUAL def_hash)
  string(APPEND failures "journal: runs exit ${rec_rc}/${def_rc}, hashes '${rec_hash}' (file) and "
         "'${def_hash}' (defaults) must exist and differ\n${rec_err}\n${def_err}\n")
endif()
string(FIND "${rep_out}" "replay reproduced the run: ${rec_hash}" at)
if(NOT rep_rc EQUAL 0 OR at EQUAL -1)
  string(APPEND failures "replay: exit ${rep_rc}, expected 0 and 'replay reproduced the run: "
         "${rec_hash}'\n${rep_out}\n${rep_err}\n")
endif()
expect_error(replay_flag "records its controller configuration" --replay "${journal}"
             --wbc-period 1 ${net})

# 4. the journal records --joint-mode: a torque-mode run replays in torque mode without the flag
# (its hash differs from the PD run of the same length, so the replay did not fall back to PD),
# and a replay asked for the other mode is refused
set(tq_journal "${OUT}/torque.journal")
file(REMOVE "${tq_journal}")
run(tq --joint-mode torque --scene flat --clock fast --duration 0.5 --journal "${tq_journal}" ${net})
run(tq_rep --replay "${tq_journal}" ${net})
string(REGEX MATCH "hash ([0-9a-f]+)" m "${tq_err}${tq_out}")
set(tq_hash "${CMAKE_MATCH_1}")
string(FIND "${tq_rep_out}" "replay reproduced the run: ${tq_hash}" at)
if(NOT tq_rc EQUAL 0 OR tq_hash STREQUAL "" OR tq_hash STREQUAL def_hash OR NOT tq_rep_rc EQUAL 0
   OR at EQUAL -1)
  string(APPEND failures "torque journal: run exit ${tq_rc} hash '${tq_hash}' (PD '${def_hash}'), "
         "replay exit ${tq_rep_rc}:\n${tq_rep_out}\n${tq_rep_err}\n")
endif()
expect_error(replay_joint_mode "was recorded with --joint-mode torque, not pd"
             --replay "${tq_journal}" --joint-mode pd ${net})

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
message(STATUS "controller file checks passed (recorded run ${rec_hash}, defaults ${def_hash})")
