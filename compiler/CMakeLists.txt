# The compiler: poly (Tps algebra) → optics (templated transfer) → paths → passes → fit → codegen,
# chained by the driver.
foreach(dir poly optics paths passes fit codegen camera driver)
  add_subdirectory(${dir})
endforeach()
