# `fire_livwo run` writes its report figures: runs the wheel corridor clip with --modes lio,full
# and checks that each mode's folder has trajectory.png and degeneracy.png and DIR has
# trajectories.png, all 1400×900 PNGs; that summary.json has `switches` (ordered stretches of the
# adaptive policy's modes covering every frame); that a run made to fail at once still writes its
# figures and stops there (--continue-after-failure runs on, same failure); and that --no-figures
# writes none.
#   cmake -DCLI=... -DSCENARIO=... -DOUT=... -P check_run_figures.cmake

# Width and height from a PNG's IHDR chunk.
function(png_size file out_w out_h)
  file(READ "${file}" head LIMIT 24 HEX)
  string(SUBSTRING "${head}" 0 16 magic)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${file} is not a PNG (starts ${magic})")
  endif()
  string(SUBSTRING "${head}" 32 8 w)
  string(SUBSTRING "${head}" 40 8 h)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  set(${out_w} ${w} PARENT_SCOPE)
  set(${out_h} ${h} PARENT_SCOPE)
endfunction()

function(expect_png file)
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "missing figure ${file}")
  endif()
  png_size("${file}" w h)
  if(NOT w EQUAL 1400 OR NOT h EQUAL 900)
    message(FATAL_ERROR "${file}: ${w}x${h}, expected 1400x900")
  endif()
endfunction()

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --modes lio,full --out "${OUT}/fan"
                        --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fire_livwo run --modes failed (${rc}): ${err}\n${out}")
endif()
foreach(m lio full)
  expect_png("${OUT}/fan/${m}/trajectory.png")
  expect_png("${OUT}/fan/${m}/degeneracy.png")
endforeach()
expect_png("${OUT}/fan/trajectories.png")
if(NOT out MATCHES "figures +[^\n]*/full/\\{trajectory.png, degeneracy.png\\}")
  message(FATAL_ERROR "stdout names no figures:\n${out}")
endif()

# switches: lio has one stretch in lio; full starts in lio and switches to livw in the corridor.
file(READ "${OUT}/fan/lio/summary.json" json)
string(JSON n LENGTH "${json}" switches)
string(JSON m0 GET "${json}" switches 0 mode)
if(NOT n EQUAL 1 OR NOT m0 STREQUAL "lio")
  message(FATAL_ERROR "lio summary.json switches: ${n} stretches, first ${m0}")
endif()
file(READ "${OUT}/fan/full/summary.json" json)
string(JSON n LENGTH "${json}" switches)
set(prev_t1 "")
set(frames_in_stretches 0)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON m GET "${json}" switches ${i} mode)
  string(JSON t0 GET "${json}" switches ${i} t_start)
  string(JSON t1 GET "${json}" switches ${i} t_end)
  string(JSON k GET "${json}" switches ${i} frames)
  if(NOT m MATCHES "^(base|lio|livr|livw|livrw)$")
    message(FATAL_ERROR "full switches[${i}]: mode '${m}' is not one the adaptive policy picks")
  endif()
  if(t1 LESS t0)
    message(FATAL_ERROR "full switches[${i}]: t_end ${t1} before t_start ${t0}")
  endif()
  if(NOT prev_t1 STREQUAL "" AND t0 LESS prev_t1)
    message(FATAL_ERROR "full switches[${i}] starts at ${t0}, before the previous ended (${prev_t1})")
  endif()
  set(prev_t1 "${t1}")
  math(EXPR frames_in_stretches "${frames_in_stretches} + ${k}")
endforeach()
# The stretches cover every frame of frames.csv once (the corridor may or may not switch: with
# the radar's points kept out of the map while the radar is off, O_G stays below its threshold).
file(STRINGS "${OUT}/fan/full/frames.csv" rows)
list(LENGTH rows n_rows)
math(EXPR n_frames "${n_rows} - 1")
if(NOT frames_in_stretches EQUAL n_frames)
  message(FATAL_ERROR "full switches cover ${frames_in_stretches} frames, frames.csv has ${n_frames}")
endif()

# A run that fails at once (any error is too large) still writes its figures.
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --mode lio --out "${OUT}/failed"
                        --quiet --max-err 0.0001 --max-err-pct 0.0001 --max-time 15
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "FAILED at")
  message(FATAL_ERROR "the failing run: status ${rc}: ${err}\n${out}")
endif()
expect_png("${OUT}/failed/trajectory.png")
expect_png("${OUT}/failed/degeneracy.png")
# It stopped at the failure; --continue-after-failure runs it to the end of the 15 s (the scores
# still end at the failure in both).
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --mode lio --out "${OUT}/failed_on"
                        --quiet --no-figures --max-err 0.0001 --max-err-pct 0.0001 --max-time 15
                        --continue-after-failure
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "FAILED at")
  message(FATAL_ERROR "the failing run with --continue-after-failure: status ${rc}: ${err}\n${out}")
endif()
file(STRINGS "${OUT}/failed/frames.csv" stopped_rows)
file(STRINGS "${OUT}/failed_on/frames.csv" continued_rows)
list(LENGTH stopped_rows n_stopped)
list(LENGTH continued_rows n_continued)
file(READ "${OUT}/failed/summary.json" stopped_json)
file(READ "${OUT}/failed_on/summary.json" continued_json)
string(REGEX MATCH "\"failure_t_s\": [^,]*" stopped_t "${stopped_json}")
string(REGEX MATCH "\"failure_t_s\": [^,]*" continued_t "${continued_json}")
if(NOT n_continued GREATER 100 OR NOT n_stopped LESS n_continued
   OR NOT stopped_t STREQUAL continued_t OR stopped_t STREQUAL "")
  message(FATAL_ERROR "stop at the failure: ${n_stopped} rows stopped, ${n_continued} continued; "
                      "${stopped_t} / ${continued_t}")
endif()

execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --mode lio --out "${OUT}/none"
                        --quiet --no-figures --max-time 15
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fire_livwo run --no-figures failed (${rc}): ${err}")
endif()
file(GLOB pngs "${OUT}/none/*.png")
if(pngs OR NOT EXISTS "${OUT}/none/summary.json")
  message(FATAL_ERROR "--no-figures: ${pngs}")
endif()
