"""The HTML tables of the results' ``_repr_html_`` (Jupyter, the documentation's notebooks).

Inline styles, because a notebook front end or a documentation theme may style a bare
``<table>`` with no cell padding at all (a name and a number then run together).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

_CELL = "padding:0.2em 0.7em;border-bottom:1px solid #ddd"
_LEFT = f"{_CELL};text-align:left"
_RIGHT = f"{_CELL};text-align:right"
_NUM = r"[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?"
_NUMBER = re.compile(rf"^{_NUM}({_NUM}j)?$")  # 8.008, -1.2e+03, -0.5+6.1j


def html_table(header: Sequence[str] | None, rows: Iterable[Sequence[object]], *,
               row_headers: bool = False) -> str:
    """An HTML table with padded cells: text left-aligned, numbers right-aligned.

    Parameters
    ----------
    header : sequence of str or None
        Column titles (HTML allowed), or None for no header row.
    rows : iterable of sequences
        The cells; each is shown with ``str``.
    row_headers : bool, optional
        Show the first cell of each row as a header (``<th>``).

    Returns
    -------
    str

    Examples
    --------
    >>> html = html_table(["mode", "f (Hz)"], [["bounce", "0.96"]])
    >>> html.count("<th"), html.count("<td"), "padding" in html
    (2, 2, True)
    """
    def cell(tag: str, value: object) -> str:
        text = str(value)
        numeric = _NUMBER.match(text) is not None
        return f"<{tag} style='{_RIGHT if numeric else _LEFT}'>{text}</{tag}>"

    out = ["<table style='border-collapse:collapse'>"]
    if header is not None:
        out.append("<tr>" + "".join(cell("th", h) for h in header) + "</tr>")
    for row in rows:
        cells = [cell("th" if row_headers and i == 0 else "td", v) for i, v in enumerate(row)]
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "".join(out)
