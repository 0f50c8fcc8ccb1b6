fit double-gauss-angenieux --degree 5
