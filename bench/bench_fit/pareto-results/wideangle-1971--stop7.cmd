fit wideangle-1971 --degree 7 --fit-plane stop --field-map auto --print-after=setup
