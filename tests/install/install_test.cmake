# tests/install/CMakeLists.txt runs this with cmake -P and
#   FAMC_BUILD_DIR     the famcbench build to install (built already)
#   FAMC_WORK_DIR      scratch folder, emptied first: prefix/, build/, out/
#   FAMC_EXAMPLE_DIR   examples/custom_coder
#   FAMC_CXX_COMPILER, FAMC_CXX_LAUNCHER, FAMC_BUILD_TYPE, FAMC_CXX_FLAGS,
#   FAMC_CXX_FLAGS_CONFIG   that build's compiler, launcher, type and flags
# Every step's failure stops the test with the step's output.
cmake_minimum_required(VERSION 3.25)

function(famc_fail)
  string(JOIN "" text ${ARGN})
  message(FATAL_ERROR "install test: ${text}")
endfunction()

# famc_run(STEP EXPECTED_RC COMMAND...): runs COMMAND; its exit status must be
# EXPECTED_RC; its stdout and stderr go to famc_stdout / famc_stderr.
function(famc_run step expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT "${rc}" STREQUAL "${expected_rc}")
    famc_fail("${step}: exit status ${rc}, expected ${expected_rc}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(famc_stdout "${out}" PARENT_SCOPE)
  set(famc_stderr "${err}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${FAMC_WORK_DIR}")
set(prefix "${FAMC_WORK_DIR}/prefix")
set(build "${FAMC_WORK_DIR}/build")
set(out "${FAMC_WORK_DIR}/out")

# 1. The install: headers under include/famcbench with the source tree's
# layout, the package files, the tool; nothing of the tests.
famc_run("cmake --install" 0 "${CMAKE_COMMAND}" --install "${FAMC_BUILD_DIR}" --prefix "${prefix}")
file(GLOB_RECURSE config_files "${prefix}/*/famcbenchConfig.cmake" "${prefix}/*/famcbenchConfigVersion.cmake")
list(LENGTH config_files n)
if(NOT n EQUAL 2)
  famc_fail("expected famcbenchConfig.cmake and famcbenchConfigVersion.cmake under ${prefix}, found: ${config_files}")
endif()
foreach(f include/famcbench/codec/core/status.h include/famcbench/codec/pipeline/registry.h
          include/famcbench/bench/runner/sweep.h bin/famcbench share/famcbench/report-web/index.html
          share/famcbench/report-web/viewer.js share/famcbench/report-web/colors.json)
  if(NOT EXISTS "${prefix}/${f}")
    famc_fail("${prefix}/${f} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE stray "${prefix}/include/famcbench/tests/*" "${prefix}/include/famcbench/bench/cli/*"
     "${prefix}/include/*.cc")
if(stray)
  famc_fail("installed files that are not the public headers: ${stray}")
endif()

# 2. The example, out of tree, against the prefix only.
string(TOUPPER "${FAMC_BUILD_TYPE}" config_upper)
set(configure_args -S "${FAMC_EXAMPLE_DIR}" -B "${build}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DCMAKE_CXX_COMPILER=${FAMC_CXX_COMPILER}"
    "-DCMAKE_BUILD_TYPE=${FAMC_BUILD_TYPE}" "-DCMAKE_CXX_FLAGS=${FAMC_CXX_FLAGS}"
    "-DCMAKE_CXX_FLAGS_${config_upper}=${FAMC_CXX_FLAGS_CONFIG}")
if(FAMC_CXX_LAUNCHER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${FAMC_CXX_LAUNCHER}")
endif()
famc_run("configure examples/custom_coder" 0 "${CMAKE_COMMAND}" ${configure_args})
famc_run("build examples/custom_coder" 0 "${CMAKE_COMMAND}" --build "${build}" -j1)
famc_run("custom_coder_sweep" 0 "${build}/custom_coder_sweep" "${FAMC_EXAMPLE_DIR}/sweep.json" "${out}")
set(example_stdout "${famc_stdout}")
foreach(expected "coder 'uniform-quant' (id 255)" "built-in registry: corrupt input: ")
  string(FIND "${example_stdout}" "${expected}" at)
  if(at EQUAL -1)
    famc_fail("custom_coder_sweep did not print \"${expected}\":\n${example_stdout}")
  endif()
endforeach()

# 3. The installed tool (the built-in registry) parses the container of the
# example's stream but refuses to decode it, naming the coder: exit 2.
famc_run("famcbench decode uniform-quant.famc" 2 "${prefix}/bin/famcbench" decode "${out}/uniform-quant.famc" -o
         "${out}/refused.pc2")
string(FIND "${famc_stderr}" "coder 'uniform-quant' (id 255: a coder registered outside famcbench) is not in this registry" at)
if(at EQUAL -1 OR EXISTS "${out}/refused.pc2")
  famc_fail("famcbench decode of a uniform-quant stream: expected a refusal naming the coder, got:\n${famc_stderr}")
endif()

# 4. The results: the example's coder beside the built-in ones in one file,
# every point with real figures.
file(READ "${out}/results.json" results)
string(JSON num_vertices GET "${results}" sequences 0 num_vertices)
string(JSON num_frames GET "${results}" sequences 0 num_frames)
string(JSON num_points LENGTH "${results}" points)
set(count_uniform-quant 0)
set(count_quant-zstd 0)
set(count_lift 0)
set(last_bytes 0)
set(last_error "")
math(EXPR last "${num_points} - 1")
foreach(i RANGE ${last})
  string(JSON label GET "${results}" points ${i} label)
  string(JSON bytes GET "${results}" points ${i} rate bytes)
  string(JSON kbps GET "${results}" points ${i} rate kbps)
  set(where "results.json points[${i}] (${label})")
  if(NOT DEFINED count_${label})
    famc_fail("${where}: a label the example's config does not have")
  endif()
  math(EXPR count_${label} "${count_${label}} + 1")
  if(NOT bytes GREATER 0 OR NOT kbps GREATER 0)
    famc_fail("${where}: rate.bytes = ${bytes}, rate.kbps = ${kbps}: not a real rate")
  endif()
  # A JSON number is finite (the writer spells a NaN or an infinity null).
  foreach(metric kg da_vertex rmse max_err)
    string(JSON type TYPE "${results}" points ${i} distortion ${metric})
    string(JSON value GET "${results}" points ${i} distortion ${metric})
    if(NOT type STREQUAL "NUMBER" OR value LESS 0)
      famc_fail("${where}: distortion.${metric} = ${value} (${type}): not a finite error")
    endif()
  endforeach()
  if(label STREQUAL "uniform-quant")
    # Its residual is 3·V·(F−1) indices of q bits, the last byte padded; up
    # the ladder (q = 6, 8, 10) the bytes grow and the error falls.
    string(JSON q GET "${results}" points ${i} swept value)
    string(REGEX REPLACE "\\.0*$" "" q "${q}")
    string(JSON residual GET "${results}" points ${i} rate bytes_by_chunk residual)
    math(EXPR expected "(3 * ${num_vertices} * (${num_frames} - 1) * ${q} + 7) / 8")
    if(NOT residual EQUAL expected)
      famc_fail("${where}: q = ${q}: ${residual} residual bytes, expected ${expected}")
    endif()
    string(JSON error GET "${results}" points ${i} distortion da_vertex)
    if(NOT bytes GREATER last_bytes OR (NOT last_error STREQUAL "" AND NOT error LESS last_error))
      famc_fail("${where}: q = ${q}: ${bytes} bytes, da_vertex ${error} after ${last_bytes} bytes, da_vertex "
                "${last_error}: not up the ladder")
    endif()
    set(last_bytes ${bytes})
    set(last_error ${error})
  endif()
endforeach()
if(NOT count_uniform-quant EQUAL 3 OR NOT count_quant-zstd EQUAL 3 OR NOT count_lift EQUAL 3)
  famc_fail("results.json: ${count_uniform-quant} uniform-quant, ${count_quant-zstd} quant-zstd and ${count_lift} "
            "lift points, expected 3 of each")
endif()
# 5. The installed tool writes a report (its pages are installed under
# share/famcbench/report-web, checked in step 1, and found beside the binary:
# bench/cli/report_command.cc) of a results file that has a coder it does
# not know.
famc_run("famcbench report" 0 "${prefix}/bin/famcbench" report "${out}/results.json" -o "${out}/report"
         --no-default-viewers)
foreach(f index.html sequence.html viewer.html lib/three.min.js data/report.js)
  if(NOT EXISTS "${out}/report/${f}")
    famc_fail("famcbench report: ${out}/report/${f} was not written")
  endif()
endforeach()

message(STATUS "install test: ${num_points} points in ${out}/results.json, uniform-quant beside quant-zstd and lift")
