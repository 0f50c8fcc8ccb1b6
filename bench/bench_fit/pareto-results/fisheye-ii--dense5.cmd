fit fisheye-ii --degree 5
