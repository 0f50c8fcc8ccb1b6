fit double-gauss-angenieux --degree 7
