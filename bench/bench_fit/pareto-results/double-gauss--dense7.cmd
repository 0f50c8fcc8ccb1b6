fit double-gauss --degree 7
