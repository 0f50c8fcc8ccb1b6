fit fisheye-iii --degree 7 --fit-flops 600 --fit-degree 11
