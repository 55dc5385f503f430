# smear_add_library(NAME SOURCES ... DEPS ...): a library under <module>/ with its public
# headers in <module>/include/smear/<module>/, exported as smear::<NAME> in an export set of
# its own (<libdir>/cmake/smear/smear_<NAME>Targets.cmake), so find_package(smear COMPONENTS
# NAME) defines only the targets asked for and their smear dependencies. Static by default;
# -DBUILD_SHARED_LIBS=ON builds versioned shared libraries (SONAME libsmear_NAME.so.MAJOR.MINOR:
# before 1.0 a minor release may change the ABI) that find each other through their RUNPATH.
function(smear_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(smear_${name} ${ARG_SOURCES})
  add_library(smear::${name} ALIAS smear_${name})
  set_target_properties(smear_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME smear_${name}
    POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  if(BUILD_SHARED_LIBS)  # calibrate finds analytic beside it
    set_target_properties(smear_${name} PROPERTIES INSTALL_RPATH "$ORIGIN")
  endif()
  target_include_directories(smear_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(smear_${name} PUBLIC cxx_std_20)
  target_link_libraries(smear_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
    $<BUILD_INTERFACE:smear_warnings>)
  install(TARGETS smear_${name} EXPORT smear_${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT smear_${name}Targets NAMESPACE smear:: FILE smear_${name}Targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smear)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
