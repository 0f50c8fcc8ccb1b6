# polyc_optics: the templated optical events (one source for the exact tracer and the Taylor
# expansion), the exact tracer and the construction kit. Uses poly; reads n(λ)
# from frontend/dispersion.h (header-only data + template).
file(GLOB POLYC_OPTICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(polyc_optics STATIC ${POLYC_OPTICS_SOURCES})
target_include_directories(polyc_optics PUBLIC ${POLYC_SOURCE_INCLUDES})
target_link_libraries(polyc_optics PUBLIC polyc_poly polyc_abi PRIVATE $<BUILD_INTERFACE:polyc_warnings>)
