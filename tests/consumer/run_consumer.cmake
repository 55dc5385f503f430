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
     -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
     -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON)  # all three libraries without Eigen (build-only)
step("${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
step("${WORK_DIR}/build/smear_consumer")
# the analytic library alone, with NLopt and OpenMP out of reach: configures, links, runs
step("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer/analytic_only" -B "${WORK_DIR}/build-analytic"
     ${generator_args} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
     -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON
     -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON)  # Eigen is private to the build
step("${CMAKE_COMMAND}" --build "${WORK_DIR}/build-analytic")
step("${WORK_DIR}/build-analytic/smear_analytic_consumer")
# an unknown required component fails the configure and names them (CMake wraps the line)
file(MAKE_DIRECTORY "${WORK_DIR}/unknown")
file(WRITE "${WORK_DIR}/unknown/CMakeLists.txt"
     "cmake_minimum_required(VERSION 3.20)\nproject(u LANGUAGES CXX)\nfind_package(smear REQUIRED COMPONENTS analytic geomodel)\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${WORK_DIR}/unknown" -B "${WORK_DIR}/unknown/build"
                ${generator_args} "-DCMAKE_PREFIX_PATH=${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "smear has no component \"geomodel\" \\(its components:")
  message(FATAL_ERROR "an unknown required component: expected a failed configure naming it (${rc})\n${err}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
