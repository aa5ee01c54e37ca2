"""Every diagnostic code with its severity and a one-line title.

Codes are stable: E00xx files, E01xx reading, E02xx form and field shapes, E03xx meaning
(names, arities, variables, stratification), W04xx warnings. ``docs/diagnostics/CODE.md`` holds
each code's page (``icarus explain CODE``).
"""

from __future__ import annotations

CODES: dict[str, tuple[str, str]] = {
    # files
    "E0001": ("error", "the file cannot be read"),
    "E0002": ("error", "the file is not UTF-8 text"),
    "E0003": ("error", "the file is too large"),
    "E0004": ("error", "the file holds no program"),
    # reading
    "E0101": ("error", "unclosed parenthesis"),
    "E0102": ("error", "unexpected closing parenthesis"),
    "E0103": ("error", "unterminated string"),
    "E0104": ("error", "unterminated block comment"),
    "E0105": ("error", "unexpected character"),
    "E0106": ("error", "a quote with nothing to quote"),
    "E0107": ("error", "nesting too deep"),
    "E0108": ("error", "number out of range"),
    # shapes
    "E0201": ("error", "unknown top-level form"),
    "E0202": ("error", "malformed clause head"),
    "E0203": ("error", "unknown keyword"),
    "E0204": ("error", "malformed field"),
    "E0205": ("error", "field given twice"),
    "E0206": ("error", "keyword without a value"),
    "E0207": ("error", "skill with both or neither of :subgoals and :actions"),
    "E0208": ("error", "malformed action"),
    "E0209": ("error", "bad program option"),
    "E0210": ("error", "expected a number"),
    "E0211": ("error", "unknown environment"),
    "E0212": ("error", "operator with both or neither of :subskills and :action"),
    "E0213": ("error", "skill clause mixing the two dialects"),
    # meaning
    "E0301": ("error", "undefined concept"),
    "E0302": ("error", "wrong number of arguments"),
    "E0303": ("error", "clauses of one concept or operator with different arities"),
    "E0304": ("error", "recursion through negation"),
    "E0305": ("error", "skill head is not a concept"),
    "E0306": ("error", "variable bound by nothing"),
    "E0307": ("error", "pivot variable in no numeric test"),
    "E0308": ("error", "unknown test function"),
    "E0309": ("error", "wrong number of arguments to a test function"),
    "E0310": ("error", "unknown percept type"),
    "E0311": ("error", "unknown percept attribute"),
    "E0312": ("error", "unknown action"),
    "E0313": ("error", "wrong number of arguments to an action"),
    "E0314": ("error", "undefined operator"),
    # warnings
    "W0401": ("warning", "concept never used"),
    "W0402": ("warning", "skill no goal can reach"),
    "W0403": ("warning", "variable used only once"),
    "W0404": ("warning", "priority is not a positive number"),
    "W0405": ("warning", "operator no problem or goal can reach"),
    "W0406": ("warning", "goal constraint has no effect"),
    "W0407": ("warning", "join is an unconstrained cross product"),
}
