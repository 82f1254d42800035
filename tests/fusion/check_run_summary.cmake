# Runs `fire_livwo run` on a clip and checks its outputs: cmake -DCLI=... -DSCENARIO=...
# -DOUT=... [-DMODE=lio|livw] -P check_run_summary.cmake. Fails unless the run succeeds, writes every output file,
# and summary.json reports an unfailed run within the clip's drift bound.
if(NOT DEFINED MODE)
  set(MODE lio)
endif()
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --mode ${MODE} --out "${OUT}" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fire_livwo run failed (${rc}): ${err}")
endif()
foreach(f trajectory.tum map.pcd summary.json frames.csv ground_truth.tum)
  if(NOT EXISTS "${OUT}/${f}")
    message(FATAL_ERROR "missing output ${OUT}/${f}")
  endif()
endforeach()
file(READ "${OUT}/summary.json" json)
foreach(key mode failed distance_m avg_err_m ate_rmse_m drift_pct realtime_factor frame_ms_median
            frame_ms_p99)
  string(JSON value ERROR_VARIABLE missing GET "${json}" ${key})
  if(missing)
    message(FATAL_ERROR "summary.json has no key ${key}")
  endif()
endforeach()
string(JSON mode GET "${json}" mode)
string(JSON failed GET "${json}" failed)
string(JSON drift GET "${json}" drift_pct)
string(JSON distance GET "${json}" distance_m)
if(NOT mode STREQUAL "${MODE}" OR NOT failed STREQUAL "OFF" OR drift GREATER 0.5 OR distance LESS 25)
  message(FATAL_ERROR "unexpected summary: mode ${mode}, failed ${failed}, drift ${drift} %, "
                      "distance ${distance} m")
endif()
