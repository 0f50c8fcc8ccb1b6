# polyc_frontend: the lens DSL, importers (.fx, pbrt .dat, Zemax .zmx), glass catalog,
# paraxial trace and the validated LensSystem. Depends on nothing of compiler/.
# The glass catalogs (lenses/glass/*.csv) are embedded as one generated .cpp, in the order a
# bare glass name is looked up (docs/lens-language.md).
set(POLYC_GLASS_MAKERS SCHOTT OHARA HOYA HIKARI SUMITA CDGM)
set(POLYC_GLASS_CSVS)
foreach(maker ${POLYC_GLASS_MAKERS})
  string(TOLOWER ${maker} file)
  if(maker STREQUAL "SCHOTT")
    set(file schott-2017)
  endif()
  list(APPEND POLYC_GLASS_CSVS ${PROJECT_SOURCE_DIR}/lenses/glass/${file}.csv)
endforeach()
set(POLYC_GLASS_CPP ${CMAKE_CURRENT_BINARY_DIR}/glass_catalog_data.cpp)
string(REPLACE ";" "|" POLYC_GLASS_MAKERS_ARG "${POLYC_GLASS_MAKERS}")
string(REPLACE ";" "|" POLYC_GLASS_CSVS_ARG "${POLYC_GLASS_CSVS}")
add_custom_command(
  OUTPUT ${POLYC_GLASS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DMAKERS=${POLYC_GLASS_MAKERS_ARG}" "-DINS=${POLYC_GLASS_CSVS_ARG}"
          -DOUT=${POLYC_GLASS_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_glass.cmake
  DEPENDS ${POLYC_GLASS_CSVS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_glass.cmake
  COMMENT "Embedding the glass catalogs"
  VERBATIM)

file(GLOB POLYC_FRONTEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(polyc_frontend STATIC ${POLYC_FRONTEND_SOURCES} ${POLYC_GLASS_CPP})
target_include_directories(polyc_frontend PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_frontend PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
