fit double-gauss-1930 --degree 7 --fit-plane stop --field-map auto --print-after=setup
