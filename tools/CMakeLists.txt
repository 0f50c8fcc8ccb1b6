# Thin command-line drivers: argument parsing only, the work lives in the libraries.
add_subdirectory(lens_image)
add_subdirectory(polyc)
add_subdirectory(polyflare)
