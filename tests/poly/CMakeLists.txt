polyc_add_test(poly_test SOURCES tps_test.cpp tps_system_test.cpp print_test.cpp map_inverse_test.cpp LIBS polyc_poly)
