fit fisheye-ii --degree 7
