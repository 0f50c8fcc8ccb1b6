fit double-gauss-angenieux --degree 7 --fit-plane stop --field-map auto --print-after=setup
