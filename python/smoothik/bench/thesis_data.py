"""The thesis's own numbers (section 6), Tables 1-3, keyed by our method ids.

Each row is (% solved, % solved within limits, mean time all, mean time
solved, mean time solved within limits), times in ms as printed (the
thesis's Matlab); ``None`` where the thesis leaves a cell empty. Table 4 is
empty in the thesis.

Table 2 is printed with its pseudoinverse row empty and every row below
shifted down by one (:data:`TABLE2_AS_PRINTED`); :data:`TABLE2` reads each
printed row as the method one row above it, and has no row for ``smooth``
(the method printed last). The evidence is the times: the row printed as
"J. Weighting" (342 / 266 / 250 ms) is Table 1's TP clamping (340 / 233 /
212 ms), and the one printed as "Cont. TP Clamp." (106 / 17 / 13 ms:
failures far slower than solves) is Table 1's J. Clamping (107 / 20 / 14
ms). Our random-start numbers agree with the shifted reading
(``transpose`` 66 % within against 66.3, ``sdls`` 68 % against 65.2,
``cont_tp_clamping`` 98 % solved against 98.4).
"""

from __future__ import annotations

import itertools

Row = tuple  # (solved %, within %, t all ms, t solved ms, t within ms), entries float | None

#: Thesis names of our method ids (the tables' first column).
THESIS_NAMES: dict[str, str] = {
    "pinv": "J. Pseudoinverse",
    "transpose": "J. Transpose",
    "dls": "J. Damping",
    "filtered": "J. Filtering",
    "sdls": "Selective Damping (SD.)",
    "gradient_projection": "Gradient Projection",
    "smooth_filter": "J. Smooth Filtering (SF)",
    "tp_clamping": "TP. Clamping",
    "weighting": "J. Weighting",
    "clamping": "J. Clamping",
    "cont_tp_clamping": "Cont. TP Clamp.",
    "cont_tp_clamping_sf": "Cont. TP Clamp & SF.",
    "smooth": "Cont. TP Clamp, SF. & SD (proposed)",
    "wam_analytic_theta3": "Analytical theta3",
    "wam_analytic": "Analytical optimized",
}

TABLE1: dict[str, Row] = {
    "pinv": (100.0, 54.8, None, 11, 11),
    "transpose": (100.0, 97.7, 27, 27, 27),
    "dls": (100.0, 55.0, 11, 11, 10),
    "filtered": (100.0, 61.0, 17, 17, 17),
    "sdls": (100.0, 99.1, 18, 18, 18),
    "gradient_projection": (100.0, 33.1, 48, 48, 23),
    "smooth_filter": (100.0, 36.9, 12, 12, 13),
    "tp_clamping": (93.7, 89.1, 340, 233, 212),
    "weighting": (99.7, 53.2, 24, 24, 26),
    "clamping": (95.0, 69.5, 107, 20, 14),
    "cont_tp_clamping": (98.7, 92.9, 98, 84, 76),
    "cont_tp_clamping_sf": (98.7, 93.3, 149, 113, 99),
    "smooth": (99.8, 99.1, 52, 52, 51),
}

#: Table 2 exactly as printed (the rows are shifted by one; see :data:`TABLE2`).
TABLE2_AS_PRINTED: dict[str, Row] = {
    "pinv": (None, None, None, None, None),
    "transpose": (100.0, 49.5, 9, 9, 8),
    "dls": (100.0, 66.3, 53, 53, 60),
    "filtered": (100.0, 49.7, 9, 9, 8),
    "sdls": (100.0, 56.3, 12, 12, 12),
    "gradient_projection": (100.0, 65.2, 12, 12, 11),
    "smooth_filter": (99.9, 22.7, 53, 53, 60),
    "tp_clamping": (100.0, 50.2, 9, 9, 8),
    "weighting": (94.7, 90.8, 342, 266, 250),
    "clamping": (98.8, 48.0, 42, 28, 39),
    "cont_tp_clamping": (94.5, 63.6, 106, 17, 13),
    "cont_tp_clamping_sf": (98.4, 93.1, 107, 72, 66),
    "smooth": (98.6, 93.0, 127, 81, 77),
}

#: Order of the methods in Tables 1 and 2.
_TABLE2_ORDER = list(TABLE1)

#: Table 2 with each printed row given to the method one row above it.
TABLE2: dict[str, Row] = {
    method: TABLE2_AS_PRINTED[below] for method, below in itertools.pairwise(_TABLE2_ORDER)
}

TABLE3: dict[str, Row] = {
    "pinv": (100.0, 8.1, 48, 48, 22),
    "transpose": (60.6, 34.9, 582, 439, 432),
    "dls": (100.0, 9.3, 44, 44, 22),
    "filtered": (4.7, 0.0, 548, 43, None),
    "sdls": (99.2, 61.0, 150, 143, 137),
    "gradient_projection": (100.0, 6.1, 58, 58, 22),
    "smooth_filter": (100.0, 0.2, 42, 42, 17),
    "tp_clamping": (0.3, 0.3, 611, 24, 24),
    "weighting": (100.0, 7.4, 54, 54, 22),
    "clamping": (43.4, 14.5, 537, 113, 86),
    "cont_tp_clamping": (29.5, 29.4, 4732, 2714, 2717),
    "cont_tp_clamping_sf": (29.9, 29.7, 4791, 2832, 2843),
    "smooth": (62.1, 62.0, 3492, 1742, 1743),
    "wam_analytic_theta3": (100.0, 100.0, 324, 324, 324),
    "wam_analytic": (100.0, 100.0, 316, 316, 316),
}

#: The thesis table of each of our tables (Table 4 is empty in the thesis).
THESIS_TABLES: dict[str, dict[str, Row]] = {
    "table1": TABLE1,
    "table2": TABLE2,
    "table3": TABLE3,
    "table4": {},
}
