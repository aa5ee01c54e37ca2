"""Source text and spans: where every node and diagnostic points into a program file."""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class Span:
    """A region of source text: 1-based line and column of its start and end, and offsets.

    ``end_line``/``end_col`` point just past the last character, as Lark reports them. ``file``
    names the source the span is in (its :attr:`Source.name`; '' when unknown), so that a program
    loaded from several files (:func:`icarus.lang.loader.load_program`) locates every node and
    diagnostic in its own file. Spans compare by position only.
    """

    line: int
    col: int
    end_line: int
    end_col: int
    start: int
    end: int
    file: str = field(default="", compare=False, repr=False)

    def __str__(self) -> str:
        return f"{self.line}:{self.col}"


UNKNOWN_SPAN = Span(1, 1, 1, 1, 0, 0)


@dataclass(frozen=True)
class Source:
    """A named program text with fast offset-to-line lookups."""

    name: str
    text: str
    _line_starts: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        starts = [0]
        for i, ch in enumerate(self.text):
            if ch == "\n":
                starts.append(i + 1)
        object.__setattr__(self, "_line_starts", tuple(starts))

    @property
    def line_count(self) -> int:
        return len(self._line_starts)

    def line_text(self, line: int) -> str:
        """The text of 1-based ``line`` without its newline ('' when out of range)."""
        if line < 1 or line > len(self._line_starts):
            return ""
        start = self._line_starts[line - 1]
        end = self.text.find("\n", start)
        return self.text[start:] if end < 0 else self.text[start:end]

    def span_at(self, start: int, end: int | None = None) -> Span:
        """The span covering offsets ``start``..``end`` (one character when ``end`` is None)."""
        if end is None:
            end = min(start + 1, len(self.text)) if self.text else start
        line, col = self.position(start)
        end_line, end_col = self.position(end)
        return Span(line, col, end_line, end_col, start, end, self.name)

    def position(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset."""
        offset = max(0, min(offset, len(self.text)))
        index = bisect_right(self._line_starts, offset) - 1
        return index + 1, offset - self._line_starts[index] + 1
