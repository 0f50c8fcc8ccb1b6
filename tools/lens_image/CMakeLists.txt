# polyc_lens_image: images through a lens (`polyc image`): the planar scene (pictures, targets,
# RGB to spectra), the render loop over the camera polynomial or its exact inverse, and the
# binned comparison of renders. The tool's own library, like polyflare_lens.
add_library(polyc_lens_image STATIC picture.cpp target.cpp rgb_spectrum.cpp scene_plane.cpp lens_image.cpp
                                    image_bins.cpp)
target_include_directories(polyc_lens_image PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(polyc_lens_image PUBLIC polyc_camera polyc_flare polyc_frontend PRIVATE PNG::PNG polyc_warnings)
