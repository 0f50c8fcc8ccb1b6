#!/usr/bin/env python3
"""One-time conversion of the refractiveindex.info maker catalogs (database/data/specs/<maker>/optical/,
public domain: CC0 1.0, copyright and related rights waived) into lenses/glass/<maker>.csv, the compact
tables the frontend embeds at build time (frontend/CMakeLists.txt). The build never reads the YAML.

usage: convert_specs.py SPECS_DIR OUT_DIR     (SPECS_DIR holds ohara/, hoya/, hikari/, sumita/, cdgm/)

Each row: name, formula, nd, Vd, glass code, valid range (nm), and the formula's coefficients exactly as
the database lists them (λ in µm):
  formula 2 (Sellmeier):  n² − 1 = c0 + Σ c(2i−1) λ² / (λ² − c(2i))        (c0 is 0 in every table)
  formula 3 (polynomial): n² = c0 + Σ c(2i−1) λ^c(2i)                       (even integer exponents)
nd and Vd come from the database; where it has none they are computed from the formula at the d, F and C
lines. The six-digit glass code is the database's, else round(1000 (nd − 1)) · 1000 + round(10 Vd).
The SCHOTT folder of the same database is the 2017-01-20b catalog already shipped as schott-2017.csv
(convert_schott.py; identical coefficients, two glasses more), so it is not converted again."""
import math
import os
import re
import sys

MAKERS = ["ohara", "hoya", "hikari", "sumita", "cdgm"]
SOURCES = {}


def index(formula, c, lam_um):
    l2 = lam_um * lam_um
    if formula == 2:
        n2 = 1 + c[0] + sum(c[i] * l2 / (l2 - c[i + 1]) for i in range(1, len(c) - 1, 2))
    else:
        n2 = c[0] + sum(c[i] * lam_um ** c[i + 1] for i in range(1, len(c) - 1, 2))
    return math.sqrt(n2)


def prop(text, key):
    m = re.search(r"\n\s*" + key + r":\s*([-\d.Ee+]+)", text)
    return float(m.group(1)) if m else None


def parse(path):
    text = open(path, encoding="utf-8").read()
    entries = re.findall(r"type: formula (\d+)\s*\n\s*wavelength_range:\s*([\d.]+)\s+([\d.]+)\s*\n"
                         r"\s*coefficients:\s*(.+)", text)
    if len(entries) != 1:
        raise SystemExit(f"{path}: expected one refractive-index formula, found {len(entries)}")
    formula, lo, hi, coeffs = entries[0]
    formula = int(formula)
    c = [float(v) for v in coeffs.split()]
    if formula not in (2, 3) or len(c) % 2 != 1 or len(c) > 17:
        raise SystemExit(f"{path}: unsupported formula {formula} with {len(c)} coefficients")
    if formula == 2 and c[0] != 0:
        raise SystemExit(f"{path}: formula 2 with a constant term")
    if formula == 3 and any(e != round(e) or round(e) % 2 for e in c[2::2]):
        raise SystemExit(f"{path}: formula 3 with an exponent that is not an even integer")
    ref = re.search(r"download/data/\d+/([\w.-]+\.agf)", text)
    nd, vd, code = prop(text, "nd"), prop(text, "Vd"), prop(text, "glass_code")
    n_d, n_f, n_c = (index(formula, c, l) for l in (0.5875618, 0.4861327, 0.6562725))
    if nd is None or vd is None:
        nd, vd = round(n_d, 6), round((n_d - 1) / (n_f - n_c), 4)
    elif abs(nd - n_d) > 2e-5:
        print(f"note: {path}: nd {nd} but the formula gives {n_d:.6f}", file=sys.stderr)
    if code is None:
        code = round(1000 * (nd - 1)) * 1000 + round(10 * vd)
    return dict(formula=formula, lo=float(lo) * 1000, hi=float(hi) * 1000, c=c, nd=nd, vd=vd, code=int(code),
                source=ref.group(1) if ref else "")


def main():
    src, out = sys.argv[1], sys.argv[2]
    for maker in MAKERS:
        rows, sources = [], set()
        folder = os.path.join(src, maker)
        for f in sorted(os.listdir(folder)):
            if not f.endswith(".yml") or f == "about.yml":
                continue
            name = f[:-4]
            if "," in name or " " in name:
                raise SystemExit(f"{f}: a name the table cannot hold")
            g = parse(os.path.join(folder, f))
            sources.add(g["source"])
            coeffs = " ".join(f"{v:.10g}" for v in g["c"])
            rows.append(f"{name},{g['formula']},{g['nd']!r},{g['vd']!r},{g['code']:06d},"
                        f"{g['lo']:g},{g['hi']:g},{coeffs}")
        with open(os.path.join(out, maker + ".csv"), "w", encoding="utf-8") as fh:
            fh.write(f"# {maker.upper()} optical glass catalog ({', '.join(sorted(s for s in sources if s))}),\n")
            fh.write("# converted by lenses/glass/convert_specs.py from the refractiveindex.info database\n")
            fh.write("# (public domain, CC0 1.0: copyright and related rights waived). lambda in micrometres:\n")
            fh.write("# formula 2: n^2 - 1 = c0 + sum c(2i-1) l^2/(l^2 - c(2i)); formula 3: n^2 = c0 + sum c(2i-1) l^c(2i)\n")
            fh.write("name,formula,nd,Vd,code,lambda_min_nm,lambda_max_nm,coefficients\n")
            fh.write("\n".join(rows) + "\n")
        print(f"{maker}: {len(rows)} glasses", file=sys.stderr)


if __name__ == "__main__":
    main()
