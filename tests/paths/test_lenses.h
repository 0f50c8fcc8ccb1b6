// Lens prescriptions the paths tests run on, as .fx text (published patent data, converted into
// the project so that tests never read outside it): the Brendel tessar (US 2854889), the Canon
// 42-line anamorphic (US 3990785, 8 cylinders, two zoom positions; every housing radius set to
// 12 mm, the iris 21 mm: as published the surfaces overlap at 21 mm and it does not focus, so the
// sensor lies in front of the last surface), the Canon 70-200 zoom (US 5537259; housing radii
// 0.9x the published ones, which overlap).
#pragma once

namespace polyc::test {

inline constexpr const char* kTessarFx = R"FX(// Brendel Tessar; USP 2854889; F/2.8; EFL=100mm
#EFL		100
#FOV		24.4		// diagonal FOV

// radius	thickness	matl	index	vno		sa		ry (opt)	coating (opt)
42.97		9.8			LAK9	1.6910	54.8	19.2	
-115.33		2.1			LLF7	1.5486  45.4	19.2	
306.84		4.16		air			           	19.2
100000		4.0			IRIS			      	15
-59.06		1.87		SF7		1.6398  34.6   	17.3
40.93		10.64		air		       			17.3
183.92		7.05		LAK9	1.6910  54.8   	16.5
-48.91		79.831		air						16.5
)FX";

inline constexpr const char* kAnamorphic42Fx =
    R"FX(# sradius thickness material IOR V-no radius) [Canon anamorphic zoom, US Patent number: 3990785]
100000.0    3.50000 	abbe    	1.80518 	25.4	12
127.03100	10.80000	air	12
823.29000	11.25000	abbe    	1.75700 	47.9	12
-210.54107	0.2000  	air	12
185.31600	3.25000 	abbe    	1.75520 	27.5	12
89.33900	12.75000	abbe    	1.51633 	64.1	12
423.10000	0.20000 	air	12
95.47700	14.75000	abbe    	1.80610 	40.8	12
-786.13000	0.86/59.0      	air	12
75.52000	1.50000 	abbe    	1.67000 	57.4	12
29.01160	10.35000	air	12
43.50220	1.50000 	abbe    	1.60311 	60.7	12
27.83100	6.00000 	abbe    	1.71736 	29.5	12
156.37390	60.045/1.905    air	12
-65.62300	1.25000 	abbe    	1.58900 	48.6	12
35.9950 	3.50000 	abbe    	1.59270 	35.6	12
313.82043	2.633/2.633   	air	12
100000.0    1.50000     IRIS	                      21.0
-364.93000	3.00000 	abbe    	1.60729 	59.4	12
-74.95544	0.20000 	air	12
151.50200	3.00000 	abbe    	1.60729 	59.4	12
-134.09000	1.15000 	air	12
-52.80000	1.80000 	abbe    	1.80518 	25.4	12
-77.46800	0.20000 	air	12
77.17700	4.00000 	abbe    	1.60729 	59.4	12
443.28500	6.00000 	air	12
75.8    	1.50000 	cx_abbe    	1.80610 	40.8	12
38      	1.150000	cx_air	12
38      	4.00000 	cx_abbe    	1.48749 	70.1	12
-129.63 	60.387  	cx_air	12
46.05   	3.50000 	cx_abbe    	1.72342 	38.0	12
129.63   	3.00000 	cx_air	12
-110    	1.50000 	cx_abbe    	1.77250 	49.6	12
44.8    	4.50000 	cx_air	12
-232.49000	7.00000 	abbe    	1.62230 	53.2	12
-34.18800	2.00000 	abbe    	1.80610 	40.8	12
-103.82000	4.95000 	air	12
196.80000	1.75000 	abbe    	1.85518 	25.4	12
58.50300	6.75000 	abbe    	1.51112 	60.5	12
-128.14832	0.20000 	air	12
53.14800	5.00000 	abbe    	1.64850 	53.0	12
120.29000	BFL     	air	12
)FX";

inline constexpr const char* kCanonZoomFx = R"FX(// CANON; US PAT 5,537,259; F/2.8L; EFL=70-200
// Zoom ratio = 00x
// Variable: FL 72.10/135.00/194.01
#EFL		70	135		200		// effective focal length
#FOV		34	18.3	12		// diagonal FOV
// radius	thickness(/:var)	matl		index	vno		sa		ry(opt)
311.919		2.80				LAFN7		1.7495	35		34.2
118.63		0.42				air							34.2
128.135		8.68				NPK52A		1.497	81.6    34.2
-263.46		0.1					air							34.2
79.501		5.72				NPK52A		1.497	81.6	31.5
203.191		8.78/26.15/32.85	air							31.5
54.391		2.2					NSF57		1.847	23.8	25.2
45.859		1.13				air							25.2
51.927		8.55				NFK5		1.487	70.2	25.2
5099.30		1.64/12.89/17.23	air							25.2
-488.6		1.4					NLASF44		1.804	46.6	16.2
35.390		5.88				air							16.2
-78.125		1.4					NFK5		1.487	70.2	16.2
38.137		4.97				NSF57		1.847	23.9	16.2
417.478		2.65				air							16.2
-66.802		1.4					NLAK34		1.729	54.7	16.2
-3363.0		30.32/15.72/1.32	air							16.2
247.12		3.49				NLAK14		1.697	55.5	17.1
-99.902		0.15				air							17.1
-189.99		4.77				NPK52A		1.497	81.6	17.1
-40.553		1.45				NLASF40		1.834	37.2	17.1
-76.277		14.7/0.69/4.05		air							17.1
58.421		3.53				NLASF44		1.804	46.6	18.9
133.262		3					air							18.9
10000		0.24				IRIS						21
34.132		6.35				NPK52A		1.497	81.6	18.9
2256.763	3.72				F2			1.620	36.3	18.9
31.519		28.17				air							18.9
132.947		5.9					NKF9		1.517	52.4	18.9
-77.546		13.94				air							18.9
-39.485		1.8					NLASF40		1.834	37.2	18.9
-95.683		0.15				air							18.9
147.644		3.62				NLAF35		1.743	49.3	18.9
-205.76		54.5				air							18.9
)FX";

} // namespace polyc::test
