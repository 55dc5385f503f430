# Installs the build tree into a temporary prefix, then configures, builds and runs the
# consumer project against it. Invoked by CTest with -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
step("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
set(generator_args)
if(GENERATOR)
  set(generator_args -G "${GENERATOR}")
endif()
step("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build" ${generator_args}
     -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
step("${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
step("${WORK_DIR}/build/smear_consumer")
# the analytic library alone, with NLopt and OpenMP out of reach: configures, links, runs
step("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer/analytic_only" -B "${WORK_DIR}/build-analytic"
     ${generator_args} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
     -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON)
step("${CMAKE_COMMAND}" --build "${WORK_DIR}/build-analytic")
step("${WORK_DIR}/build-analytic/smear_analytic_consumer")
file(REMOVE_RECURSE "${WORK_DIR}")
