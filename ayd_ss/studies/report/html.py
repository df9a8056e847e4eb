"""The report's index pages: ``report.md`` and ``report.html``, with the provenance, the
tables (readable headers with units) and the figures, each linked to its file."""

from __future__ import annotations

import html
from pathlib import Path

from .files import (
    EIG_HEADERS,
    blow_off_headers,
    blow_off_range_text,
    blow_off_rows,
    md_table,
)
from .settings import (
    A_LOW,
    BLOW_OFF_FIGURE,
    FIGURES,
    LATERAL_FIGURES,
    LAYOUT_FIGURE,
    USER_FIGURES,
    ReportResult,
)

TABLE3_HEADERS = ("Damper stiffness k (N/m)", "Point", "Optimal damping c_opt (N s/m)",
                  "Minimum NMV_z (-)", "NMV_z without anti-yaw dampers (-)",
                  "Reduction of NMV_z (%)")
"""Table 3 as the report shows it. The printed paper's Table 3 values are not recorded in
the project, so no column of published values is shown beside the computed ones."""

PARAM_HEADERS = ("Parameter", "Value", "Unit", "Meaning")
PROV_HEADERS = ("Item", "Value")


def _fmt_param(v) -> str:
    if v is None:
        return "-"
    return f"{v:.6g}" if isinstance(v, (int, float)) else str(v)


def _table3_rows(t3) -> list[tuple[str, ...]]:
    from ...model.layout import POINTS

    return [(f"{r.k:.0e}", f"{POINTS[r.point]} ({r.point})", f"{r.c:.3g}", f"{r.nmv:.3f}",
             f"{r.nmv_no_ayd:.3f}", f"{r.reduction_percent:.1f}") for r in t3.rows]


def _html_table(headers, rows, left=(0,)) -> str:
    def cell(tag, i, text):
        style = " style='text-align:left'" if i in left else ""
        return f"<{tag}{style}>{text}</{tag}>"

    head = "".join(cell("th", i, html.escape(h)) for i, h in enumerate(headers))
    body = "".join("<tr>" + "".join(cell("td", i, c) for i, c in enumerate(row)) + "</tr>"
                   for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _files_list(out: Path, res: ReportResult) -> list[tuple[str, str]]:
    """(relative name, what) of the data and table files written, for the links."""
    what = {"table3.csv": "Table 3, full precision (CSV)", "table3.md": "Table 3 (Markdown)",
            "eigenfrequencies.csv": "eigenfrequencies, full precision (CSV)",
            "eigenfrequencies.md": "eigenfrequencies (Markdown)",
            "blow_off.csv": "blow-off study, full precision (CSV)",
            "blow_off.md": "blow-off study (Markdown)",
            "data/blow_off_study.json": "blow-off study, every result and setting (JSON)"}
    rows = []
    for path in res.files:
        rel = path.relative_to(out).as_posix()
        if rel in what:
            rows.append((rel, what[rel]))
        elif rel.startswith("data/"):
            rows.append((rel, "sweep dataset (NetCDF; ayd_ss.load_sweep)"))
    return rows


def write_index(out: Path, res: ReportResult, t3, modes, prov: dict, quick: bool,
                default_vehicle: bool) -> None:
    """Write ``report.md`` and ``report.html`` into ``out``."""
    what = ("Reproduction of Dumitriu & Stanica, *Effect of the Anti-Yaw Damper on Carbody "
            "Vertical Vibration and Ride Comfort of Railway Vehicle*, Applied Sciences 10, "
            "8167 (2020)." if default_vehicle else
            "The study of Dumitriu & Stanica (Applied Sciences 10, 8167, 2020) applied to a "
            "user vehicle.")
    intro = (f"{what} Low-quality track (ORE B176, A = {A_LOW:.3e} rad m), Maxwell "
             "anti-yaw dampers, EN 12299 weighting, NMV_z = 6 Phi^-1(0.95) a_w, exact "
             f"wheelset delays. Grids: {prov['grids']}."
             + ("" if prov.get("index", "").startswith("NMV_z") else
                f" Comfort-versus-speed figures (Figs 10-13, 15, 16): {prov.get('index')}; "
                "Table 3 and Fig. 14: NMV_z."))
    prov_rows = [("ayd_ss version", prov["version"]), ("git commit", prov["commit"]),
                 ("software", prov["versions"]), ("date", prov["date"]),
                 ("command", prov["command"]), ("vehicle", prov["vehicle"]),
                 ("output points", prov["points"]), ("ride index", prov.get("index", ""))]
    params = [(n, _fmt_param(v), unit, text) for n, text, unit, v in prov["params"]]
    eig_rows = [(m.name, f"{m.damped_hz:.3f}", f"{m.natural_hz:.3f}", f"{m.damping_ratio:.4f}")
                for m in modes]
    t3_rows = _table3_rows(t3)
    r0 = t3.rows[0]
    t3_title = (f"Table 3: optimal anti-yaw damping ({r0.speed_kmh:g} km/h, alpha = "
                f"{r0.alpha_deg:g} deg, track A = {r0.track_A:.4g} rad m)")
    paper_eig = ("Paper: bounce 1.17 Hz, pitch 1.46 Hz, bending 8 Hz."
                 if default_vehicle else "")
    files = _files_list(out, res)
    named = {**FIGURES, **USER_FIGURES, **LATERAL_FIGURES}
    own = {**LAYOUT_FIGURE, **BLOW_OFF_FIGURE}  # shown in their own sections
    shown = [(f, lab) for f, lab in named.items() if f in res.captions]
    shown += [(f, f) for f in res.captions if f not in named and f not in own]
    layout = [(f, lab) for f, lab in LAYOUT_FIGURE.items() if f in res.captions]
    blow_figs = [(f, lab) for f, lab in BLOW_OFF_FIGURE.items() if f in res.captions]
    listed = layout + shown + blow_figs
    bo = res.blow_off
    if bo is not None:
        s = bo.settings
        bo_intro = (f"Nonlinear anti-yaw dampers of the paper's coach: a series spring k_s = "
                    f"{s['k_s']:.3g} N/m with a bilinear dashpot, c1 = {s['c1']:.3g} N s/m up "
                    f"to the blow-off velocity v0 and c2 = {s['c2']:.3g} N s/m above it, "
                    f"alpha = {s['alpha_deg']:g} deg. NMV_z at {s['speed_kmh']:g} km/h on the "
                    "low-quality track by Gaussian equivalent linearisation (its estimated "
                    "error beside it; the nonlinear simulation is the check when it is "
                    "large); hunting speed for a lateral perturbation of "
                    f"{s['perturbation_mm']:g} mm by the describing function (linear, "
                    "small-amplitude critical speed: "
                    + ("none up to the search limit" if bo.linear_critical_speed_kmh is None
                       else f"{bo.linear_critical_speed_kmh:.1f} km/h") + ").")
        bo_range = blow_off_range_text(bo)
        bo_rows = blow_off_rows(bo)
        bo_head = blow_off_headers(bo)
    else:
        bo_intro = ("Not computed: the blow-off study models the paper's coach, and this "
                    "report is of another vehicle." if not default_vehicle else
                    "Not computed (no blow-off velocities in the settings).")

    def fig_md(fname, label):
        return [f"### {label}", "", f"[![{label}]({fname})]({fname})", "",
                f"*{label}.* {res.captions[fname]}", ""]

    def fig_html(f, lab):
        return (f"<figure id='{html.escape(f)}'><a href='{html.escape(f)}'><img "
                f"src='{html.escape(f)}' alt='{html.escape(lab)}' style='max-width:100%'></a>"
                f"<figcaption><b>{html.escape(lab)}.</b> {html.escape(res.captions[f])}"
                "</figcaption></figure>")

    # -- report.md ------------------------------------------------------------------------
    md = ["# ayd_ss report", "",
          "Contents: [Provenance](#provenance) · [Model](#model) · "
          "[Eigenfrequencies](#eigenfrequencies) · [Table 3](#table-3) · "
          "[Blow-off velocity](#blow-off-velocity) · [Figures](#figures) · [Files](#files) · "
          "[HTML version](report.html)", "",
          "## Provenance", ""]
    md += md_table(PROV_HEADERS, [(k, f"`{v}`" if k == "command" else v)
                                   for k, v in prov_rows], [":---", ":---"])
    md += ["", "Vehicle parameters:", ""]
    md += md_table(PARAM_HEADERS, params, [":---", "---:", ":---", ":---"])
    md += ["", intro, "", "## Model", ""]
    for fname, label in layout:
        md += fig_md(fname, label)
    if not layout:
        md += ["Not drawn (`--quick`).", ""]
    md += ["## Eigenfrequencies", "",
           "Carbody eigenfrequencies without anti-yaw dampers. " + paper_eig, ""]
    md += md_table(EIG_HEADERS, eig_rows, [":---", "---:", "---:", "---:"])
    md += ["", "Files: [eigenfrequencies.csv](eigenfrequencies.csv), "
           "[eigenfrequencies.md](eigenfrequencies.md).", "", "## Table 3", "", t3_title, ""]
    md += md_table(TABLE3_HEADERS, t3_rows, ["---:", ":---", "---:", "---:", "---:", "---:"])
    md += ["", "Files: [table3.csv](table3.csv), [table3.md](table3.md).", "",
           "## Blow-off velocity", "", bo_intro, ""]
    if bo is not None:
        md += md_table(bo_head, bo_rows, ["---:"] * 7 + [":---"])
        md += ["", bo_range, "", "Files: [blow_off.csv](blow_off.csv), "
               "[blow_off.md](blow_off.md)" + (", [data/blow_off_study.json]"
                                               "(data/blow_off_study.json)"
                                               if (out / "data" / "blow_off_study.json")
                                               in res.files else "") + ".", ""]
        for fname, label in blow_figs:
            md += fig_md(fname, label)
    md += ["## Figures", ""]
    if not res.captions:
        md += ["Not drawn (`--quick`: coarse grids, no figures, no data files).", ""]
    for fname, label in shown:
        md += fig_md(fname, label)
    md += ["## Files", ""]
    md += [f"- [{rel}]({rel}): {text}" for rel, text in files]
    md += [f"- [{f}]({f}): {lab}" for f, lab in listed]
    (out / "report.md").write_text("\n".join(md) + "\n")
    res.files.append(out / "report.md")

    # -- report.html ----------------------------------------------------------------------
    def link(rel, text=None):
        return f"<a href='{html.escape(rel)}'>{html.escape(text or rel)}</a>"

    prov_html = _html_table(PROV_HEADERS, [
        (html.escape(k), f"<code>{html.escape(v)}</code>" if k == "command" else html.escape(v))
        for k, v in prov_rows], left=(0, 1))
    params_html = _html_table(PARAM_HEADERS, [tuple(html.escape(c) for c in row)
                                              for row in params], left=(0, 2, 3))
    eig_html = _html_table(EIG_HEADERS, [tuple(html.escape(c) for c in row) for row in eig_rows])
    t3_html = _html_table(TABLE3_HEADERS, [tuple(html.escape(c) for c in row)
                                           for row in t3_rows], left=(1,))
    if shown:
        body = "".join(fig_html(f, lab) for f, lab in shown)
    else:
        body = "<p>Not drawn (--quick: coarse grids, no figures, no data files).</p>"
    file_items = "".join(f"<li>{link(rel)}: {html.escape(text)}</li>" for rel, text in files)
    file_items += "".join(f"<li>{link(f)}: {html.escape(lab)}</li>" for f, lab in listed)
    layout_html = ("".join(fig_html(f, lab) for f, lab in layout) if layout
                   else "<p>Not drawn (--quick).</p>")
    bo_html = f"<p>{html.escape(bo_intro)}</p>"
    if bo is not None:
        bo_files = [rel for rel in ("blow_off.csv", "blow_off.md", "data/blow_off_study.json")
                    if out / rel in res.files]
        bo_html += (_html_table(bo_head, [tuple(html.escape(c) for c in r) for r in bo_rows],
                                left=(7,))
                    + f"<p>{html.escape(bo_range)}</p><p>Files: "
                    + ", ".join(link(r) for r in bo_files) + ".</p>"
                    + "".join(fig_html(f, lab) for f, lab in blow_figs))
    page = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>ayd_ss report</title>
<style>body{{font-family:sans-serif;max-width:1200px;margin:auto;padding:0 1em}}
table{{border-collapse:collapse;margin:0.5em 0}}
td,th{{border:1px solid #aaa;padding:3px 10px;text-align:right}}
th{{background:#f2f2f2}}figure{{margin:2em 0}}</style></head><body>
<h1>ayd_ss report</h1>
<p>Contents: <a href='#provenance'>Provenance</a> · <a href='#model'>Model</a>
· <a href='#eigenfrequencies'>Eigenfrequencies</a> · <a href='#table-3'>Table 3</a>
· <a href='#blow-off-velocity'>Blow-off velocity</a> · <a href='#figures'>Figures</a>
· <a href='#files'>Files</a>
· {link("report.md", "Markdown version")}</p>
<h2 id="provenance">Provenance</h2>{prov_html}
<p>Vehicle parameters:</p>
{params_html}
<p>{html.escape(intro).replace("*", "")}</p>
<h2 id="model">Model</h2>
{layout_html}
<h2 id="eigenfrequencies">Eigenfrequencies</h2>
<p>Carbody eigenfrequencies without anti-yaw dampers. {paper_eig}</p>
{eig_html}
<p>Files: {link("eigenfrequencies.csv")}, {link("eigenfrequencies.md")}.</p>
<h2 id="table-3">Table 3</h2>
<p>{html.escape(t3_title)}</p>
{t3_html}
<p>Files: {link("table3.csv")}, {link("table3.md")}.</p>
<h2 id="blow-off-velocity">Blow-off velocity</h2>
{bo_html}
<h2 id="figures">Figures</h2>
{body}
<h2 id="files">Files</h2>
<ul>{file_items}</ul>
</body></html>
"""
    (out / "report.html").write_text(page)
    res.files.append(out / "report.html")
