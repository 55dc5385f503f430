# smear_add_library(NAME SOURCES ... DEPS ...): a library under <module>/ with its public
# headers in <module>/include/smear/<module>/, exported as smear::<NAME>.
function(smear_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(smear_${name} ${ARG_SOURCES})
  add_library(smear::${name} ALIAS smear_${name})
  set_target_properties(smear_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME smear_${name}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(smear_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(smear_${name} PUBLIC cxx_std_20)
  target_link_libraries(smear_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
    $<BUILD_INTERFACE:smear_warnings>)
  install(TARGETS smear_${name} EXPORT smearTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
