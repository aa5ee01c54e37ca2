"""Generated plan functions (runtime/codegen.py): no program text reaches the generated source, and
they derive exactly what the closure chains of the same builds derive (beliefs, degrees, order).

The expected results are the closure chains' own (``codegen.GENERATE = False``), which the rest of
the suite checks against hand-computed values; here the two paths must agree on every input,
including the awkward ones (nil, symbols where numbers are needed, NaN, -0.0, infinities, integers
beyond the range of floats, division by zero).
"""

import io
import json
import random
import re
import tokenize
from pathlib import Path

import pytest

import icarus
from icarus.runtime import codegen
from icarus.runtime.inference import Inference, beliefs_of
from icarus.runtime.values import observe

ROOT = Path(__file__).resolve().parents[2]


class mode:
    """Plans generate their functions at once (``hot=0``; a build otherwise runs its closure
    chain ``codegen.HOT`` times first) or not at all (``generate=False``)."""

    def __init__(self, generate: bool = True, hot: int | None = 0) -> None:
        self.generate, self.hot = generate, hot

    def __enter__(self):
        self.saved = codegen.GENERATE, codegen.HOT
        codegen.GENERATE = self.generate
        if self.hot is not None:
            codegen.HOT = self.hot

    def __exit__(self, *exc):
        codegen.GENERATE, codegen.HOT = self.saved


def run_both(program, percepts):
    """Beliefs (literal, degree) in order with generated functions and with closure chains."""
    out = []
    for generate in (True, False):
        with mode(generate):
            engine = Inference(program)
            out.append([tuple(b) for b in beliefs_of(engine.run(observe(percepts)))])
    return out


class recorded_sources:
    """Inside it, every generated function's text is appended to the list it gives."""

    def __enter__(self) -> list[str]:
        self.texts: list[str] = []
        self.original = original = codegen.Source.function
        texts = self.texts

        def record(source):
            texts.append(source.text())
            return original(source)
        codegen.Source.function = record
        return texts

    def __exit__(self, *exc):
        codegen.Source.function = self.original


def sources_of(program, percepts) -> list[str]:
    """The text of every function generated while inferring from ``percepts``."""
    with recorded_sources() as texts, mode():
        Inference(program).run(observe(percepts))
    return texts


HOSTILE = ['__import__("os").system("echo pwned")', "a\"b'c", "line\nbreak\\", "); exit(1); (", "{0}%s",
           "K0", "v1", "__builtins__"]
ALLOWED_NAME = re.compile(r"^(?:[A-Za-z]\d+|_[A-Za-z0-9]+|env|entry|meter|candidates|next_check|check|percepts|"
                          r"by_type|by_attr|indexes|get|lookup|attrs|raw|name|relations|delta|facts|append|add|def|for|in|if|not|or|and|is|"
                          r"try|except|continue|return|else|None)$")


def test_hostile_symbols_and_strings_never_reach_the_generated_source():
    quoted = [h.replace("\\", "\\\\").replace('"', '\\"') for h in HOSTILE]
    text = "(create-concepts\n" + "".join(
        f'  ((odd{i} ?x) :percepts ((thing ?x label "{q}" size ?s) (other ?y size ?s))'
        f' :tests ((equal ?x "{q}") (< ?s 918273645.5)))\n'
        for i, q in enumerate(quoted)) + ")"
    program = icarus.loads(text)
    percepts = [("thing", h, {"label": h, "size": 3}) for h in HOSTILE] + [("other", "o", {"size": 3})]
    texts = sources_of(program, percepts)
    assert len(texts) == len(HOSTILE)  # one generated function per clause ran
    for source in texts:
        for h in HOSTILE:
            if not re.fullmatch(r"[Kv]\d", h):  # "K0"/"v1" are also names the generator itself uses
                assert h not in source
        assert "918273645" not in source and "thing" not in source and "label" not in source
        for tok in tokenize.generate_tokens(io.StringIO(source).readline):
            assert tok.type != tokenize.STRING, tok
            if tok.type == tokenize.NAME:
                assert ALLOWED_NAME.match(tok.string), tok.string
            if tok.type == tokenize.NUMBER:
                assert re.fullmatch(r"\d+|0\.0|1\.0", tok.string), tok.string
    generated, closures = run_both(program, percepts)
    assert generated == closures
    # hand check: (equal ?x "...") compares the canonical (lower-cased) name with the exact string,
    # so only the all-lower-case names without upper-case letters match: all of HOSTILE but "K0"/"v1"
    assert {lit[0] for lit, _ in generated} == {f"odd{i}" for i, h in enumerate(HOSTILE) if h == h.lower()}


FUNCTIONS = ["+", "-", "*", "/", "abs", "min", "max", "sqrt", "1+", "1-", "mod", "floor", "round", "sin", "cos",
             "tan", "atan", "=", "/=", "<", "<=", ">", ">=", "equal", "eq", "neq", "null", "not", "and", "or"]
VALUES = [0, 1, -1, 2.5, -0.0, 0.0, 3, 1e308, 10 ** 400, None, "red", "t", float("nan"), float("inf"), -7, 0.1, 2, "ab"]


def random_expr(rng: random.Random, depth: int) -> str:
    if depth == 0 or rng.random() < 0.3:
        return rng.choice(["?a", "?b", "?c", "?a", "?b", "2", "0", "-1.5", "nil", "red", "1e308"])
    fn = rng.choice(FUNCTIONS)
    n = {"sqrt": 1, "1+": 1, "1-": 1, "floor": 1, "round": 1, "sin": 1, "cos": 1, "tan": 1, "abs": 1,
         "null": 1, "not": 1, "mod": 2, "/=": 2, "equal": 2, "eq": 2, "neq": 2}.get(fn, rng.choice([1, 2, 2, 2, 3]))
    if fn == "atan":
        n = rng.choice([1, 2])
    return "(" + " ".join([fn] + [random_expr(rng, depth - 1) for _ in range(n)]) + ")"


@pytest.mark.parametrize("seed", range(24))
def test_generated_tests_agree_with_the_closures_on_random_expressions(seed):
    rng = random.Random(seed)
    clauses = []
    for i in range(40):
        e = random_expr(rng, 3)
        # the expression twice, so that its calls become shared subexpressions (let steps) too
        tests = f"{e} (not (null {e}))" if rng.random() < 0.5 else e
        clauses.append(f"((c{i} ?x ?y) :percepts ((p ?x a ?a b ?b) (q ?y c ?c)) :tests ({tests}))")
    text = "(create-concepts " + "\n".join(clauses) + ")"
    try:
        program = icarus.loads(text)
    except icarus.ProgramError:  # a random arity the analyzer refuses: try the clauses one by one
        kept = []
        for c in clauses:
            try:
                icarus.loads(f"(create-concepts {c})")
                kept.append(c)
            except icarus.ProgramError:
                pass
        program = icarus.loads("(create-concepts " + "\n".join(kept) + ")")
    percepts = [("p", f"p{i}", {"a": rng.choice(VALUES), "b": rng.choice(VALUES)}) for i in range(8)]
    percepts += [("q", f"q{i}", {"c": rng.choice(VALUES)}) for i in range(4)]
    generated, closures = run_both(program, percepts)
    assert generated == closures


@pytest.mark.parametrize("seed", range(24))
def test_a_run_of_tests_sharing_one_try_agrees_with_the_closures(seed):
    """Three random tests a clause, some failing by an error (division by zero, a symbol where a
    number is needed, math domain errors): the tests written into one ``try`` fail a binding
    exactly where each test's own closure would."""
    rng = random.Random(200 + seed)
    kept = []
    for i in range(30):
        tests = " ".join(random_expr(rng, 2) for _ in range(3))
        clause = f"((t{i} ?x ?y) :percepts ((p ?x a ?a b ?b) (q ?y c ?c)) :tests ({tests}))"
        try:
            icarus.loads(f"(create-concepts {clause})")
        except icarus.ProgramError:  # a random arity the analyzer refuses
            continue
        kept.append(clause)
    program = icarus.loads("(create-concepts " + "\n".join(kept) + ")")
    percepts = [("p", f"p{i}", {"a": rng.choice(VALUES), "b": rng.choice(VALUES)}) for i in range(8)]
    percepts += [("q", f"q{i}", {"c": rng.choice(VALUES)}) for i in range(4)]
    shared = [t for t in sources_of(program, percepts)
              if re.search(r"try:\n( +)if .*: continue\n\1if ", t)]
    assert shared, "no clause had a run of inline tests in one try"
    generated, closures = run_both(program, percepts)
    assert generated == closures


@pytest.mark.parametrize("seed", range(24))
def test_generated_graded_tests_agree_with_the_closures(seed):
    """Graded comparisons (pivot ?a) of random expressions: the same beliefs and degrees."""
    rng = random.Random(100 + seed)
    kept = []
    for i in range(40):
        op = rng.choice(["<", "<=", ">", ">=", "="])
        x, c = random_expr(rng, 2), random_expr(rng, 2)
        if rng.random() < 0.5:
            x, c = c, x
        clause = (f"((g{i} ?x ?y) :percepts ((p ?x a ?a b ?b) (q ?y c ?c)) :tests (({op} {x} {c}))"
                  f" :pivot (?a) :tolerance {rng.choice(['0.5', '2', '1e-300'])})")
        try:
            icarus.loads(f"(create-concepts {clause})")
        except icarus.ProgramError:  # a random arity or a pivot the analyzer refuses
            continue
        kept.append(clause)
    assert len(kept) > 10
    program = icarus.loads("(create-concepts " + "\n".join(kept) + ")")
    percepts = [("p", f"p{i}", {"a": rng.choice(VALUES), "b": rng.choice(VALUES)}) for i in range(8)]
    percepts += [("q", f"q{i}", {"c": rng.choice(VALUES)}) for i in range(4)]
    generated, closures = run_both(program, percepts)
    assert generated == closures


def test_a_two_sided_graded_test_is_written_out():
    """(< (+ ?a 1) 3) with ?a = 3 and tolerance 2: degree 1 - (4 - 3) / 2 = 0.5 (by hand), from
    the generated function's own curve call (no closure for the degree)."""
    program = icarus.loads("(create-concepts ((near ?x) :percepts ((p ?x a ?a)) :tests ((< (+ ?a 1) 3))"
                           " :pivot (?a) :tolerance 2))")
    percepts = [("p", "p1", {"a": 3}), ("p", "p2", {"a": "red"}), ("p", "p3", {"a": 1})]
    [text] = sources_of(program, percepts)
    assert re.search(r"x\d+ = \(v\d+ \+ K\d+\)", text)
    # no closure at all: not for the degree, and not the finish step's unbound-head fallback
    # (the pattern binds ?x, so the head can never be unbound and no check is written)
    assert len(re.findall(r"K\d+\(env\)", text)) == 0
    assert "_UNBOUND in h0" not in text
    generated, closures = run_both(program, percepts)
    assert generated == closures == [(("near", "p1"), 0.5), (("near", "p3"), 1.0)]


def test_a_head_variable_no_pattern_binds_is_still_checked_in_generated_code():
    """The analyzer rejects this clause; run unchecked, the generated function keeps the check and
    fails as the closures do (test_inference's message), not with a head holding no value."""
    from icarus.lang import Source, parse_source

    program, _ = parse_source(Source("bad.icr", "(create-concepts ((bad ?x ?y) :percepts ((v ?x))))"))
    with recorded_sources() as texts, mode(), \
            pytest.raises(icarus.RuntimeProblem, match=r"bad.icr:1:19: .* has a head variable"):
        Inference(program).run(observe([("v", "a", {})]))
    [text] = texts  # the failure came from the generated function's check
    assert "_UNBOUND in h0" in text


@pytest.mark.parametrize("name", ["driving.icr", "driving-fixed-goals.icr"])
def test_a_driving_trace_is_the_same_with_generated_functions(name):
    import sim
    from icarus.drive import Drive

    traces = []
    # generated at once, after the closure chains' first runs (the default), closure chains only
    for generate, hot in ((True, 0), (True, None), (False, None)):
        with mode(generate, hot):
            drive = Drive(icarus.load(ROOT / "programs" / name), sim.load_scenario("default"), record_beliefs=True)
            traces.append([json.dumps(drive.cycle().record, sort_keys=True) for _ in range(150)])
    assert traces[0] == traces[1] == traces[2]


def test_a_build_runs_its_closure_chain_first_then_its_generated_function():
    """With ``codegen.HOT = 2`` the first two runs of a build take its closure chain, the third
    generates its function and every later run takes that; the beliefs are the same throughout."""
    program = icarus.loads("(create-concepts ((big ?x ?v) :percepts ((obj ?x v ?v)) :tests ((> ?v 1))))")
    with mode(hot=2):
        engine = Inference(program)
        plan = engine.plan_of(program.concepts[0])
        kinds, beliefs = [], []
        for v in (2, 3, 0, 5):  # a value that changes every cycle, so the clause runs every cycle
            beliefs.append([tuple(b) for b in beliefs_of(engine.run(observe([("obj", "a", {"v": v})])))])
            kinds.append(plan.entry.__code__.co_filename == "<icarus plan>")
    assert kinds == [False, False, True, True]
    assert beliefs == [[(("big", "a", 2), 1.0)], [(("big", "a", 3), 1.0)], [], [(("big", "a", 5), 1.0)]]


def test_a_plans_warmup_multiplies_the_runs_before_its_function_is_generated():
    """``warmup=2`` with ``codegen.HOT = 2``: four runs on the closure chain, then generated (skill
    clauses' plans use skills.SKILL_WARMUP); the beliefs are the same throughout."""
    program = icarus.loads("(create-concepts ((big ?x ?v) :percepts ((obj ?x v ?v)) :tests ((> ?v 1))))")
    with mode(hot=2):
        engine = Inference(program)
        plan = engine.plan_of(program.concepts[0])
        plan.warmup = 2  # before its first build
        kinds, beliefs = [], []
        for v in (2, 3, 4, 5, 6, 7):
            beliefs.append(len(beliefs_of(engine.run(observe([("obj", "a", {"v": v})])))))
            kinds.append(plan.entry.__code__.co_filename == "<icarus plan>")
    assert kinds == [False, False, False, False, True, True]
    assert beliefs == [1] * 6


@pytest.mark.parametrize("seed", range(24))
def test_generated_values_agree_with_the_closures(seed):
    """codegen.generate_values (skill action arguments) against compile_expr on random
    expressions and values: the same value (type and every bit: repr) or, where the closure fails,
    None (the caller then asks the closure why)."""
    from icarus.runtime.functions import EvalFailure, compile_expr

    rng = random.Random(200 + seed)
    slots = {"?a": 0, "?b": 1, "?c": 2}
    checked = 0
    for _ in range(60):
        text = random_expr(rng, 3)
        try:
            [action] = icarus.loads("(create-concepts ((g ?a ?b ?c) :percepts ((p ?a a ?b b ?c))))"
                                    f"(create-skills ((g ?a ?b ?c) :actions ((*do {text}))))").skills[0].actions
        except icarus.ProgramError:
            continue
        [expr] = action.args
        fast = codegen.generate_values([expr], slots)
        if fast is None:
            continue
        closure = compile_expr(expr, slots)
        for _ in range(12):
            env = [rng.choice(VALUES) for _ in range(3)]
            try:
                expected = closure(env)
            except EvalFailure:
                assert fast(env) is None, text
                continue
            [got] = fast(env)
            assert (type(got), repr(got)) == (type(expected), repr(expected)), (text, env)
            checked += 1
    assert checked > 50


def test_degree_conversions_written_as_products_are_the_library_functions_bit_for_bit():
    """Generated trigonometry multiplies by _D2R / _R2D where the closures call math.radians /
    math.degrees: the same double, for numbers of every magnitude, ints, zeros of both signs and
    infinities; a number too large for a float fails (OverflowError) either way."""
    import math
    import struct

    d2r, r2d = codegen._GLOBALS["_D2R"], codegen._GLOBALS["_R2D"]
    rng = random.Random(7)
    values = [rng.uniform(-720, 720) for _ in range(20000)] + list(range(-1000, 1001))
    values += [rng.choice((1, -1)) * 10 ** rng.uniform(-320, 308) for _ in range(20000)]
    values += [0.0, -0.0, math.inf, -math.inf, 5e-324, 1.7976931348623157e308, 2 ** 53 + 1]
    bits = lambda x: struct.pack("<d", x)  # noqa: E731
    assert all(bits(math.radians(x)) == bits(x * d2r) for x in values)
    assert all(bits(math.degrees(x)) == bits(x * r2d) for x in values)
    for convert, factor in ((math.radians, d2r), (math.degrees, r2d)):
        with pytest.raises(OverflowError):
            convert(10 ** 400)
        with pytest.raises(OverflowError):
            10 ** 400 * factor


def test_skill_actions_of_one_shape_share_their_code_and_constants_keep_their_types():
    """Two clauses write ``(*put (+ ?v 1))`` (one also binds ?w): they share one compiled action;
    ``(*put 1)`` and ``(*put 1.0)`` are not one shape (1 is not 1.0). Twelve cycles, so that the
    generated functions (after codegen.HOT = 8 runs) run too; the values by hand: v + 1 and the
    constants with their own types."""
    from .envs import ScriptedEnv

    program = icarus.loads("""
        (create-concepts ((a ?x) :percepts ((dial ?x v ?v)) :tests ((< ?v 0)))
                         ((b ?x) :percepts ((dial ?x v ?v)) :tests ((< ?v 0))))
        (create-skills ((a ?x) :percepts ((dial ?x v ?v w ?w)) :actions ((*put (+ ?v 1)) (*put 1)))
                       ((b ?x) :percepts ((dial ?x v ?v)) :actions ((*put (+ ?v 1)) (*put 1.0))))
        (create-goals ((a d) :nominate nil :priority 2) ((b d) :nominate nil :priority 1))""")
    env = ScriptedEnv(lambda cycle: [("dial", "d", {"v": cycle, "w": 0})], {"*put": ()})
    agent = icarus.Agent(program, env)
    for _ in range(12):
        agent.step()
    for cycle in range(12):
        assert [repr(args) for _name, args in env.executed(cycle)] == [f"({cycle + 1},)", "(1,)", f"({cycle + 1},)",
                                                                      "(1.0,)"]
    assert len(agent.skills._actions) == 4 and len(agent.skills._shapes) == 3


def test_a_chained_comparison_inside_an_expression_still_fails_on_its_last_argument():
    """Found by running the random agreement tests over many more seeds: Python's ``a < b < c``
    stops at a false first pair, the closures evaluate every argument first. (round nan) fails, so
    (< 1 0 (round ?a)) fails -- and so does an ``or`` over it, and an action argument holding it --
    although its first pair alone (1 < 0) is false."""
    from icarus.runtime.functions import EvalFailure, compile_expr

    nan = float("nan")
    program = icarus.loads("(create-concepts ((c ?x) :percepts ((p ?x a ?a)) :tests ((or (< 1 0 (round ?a)) (> 1 0)))))")
    for a, wanted in ((nan, []), (2, [(("c", "p1"), 1.0)])):
        generated, closures = run_both(program, [("p", "p1", {"a": a})])
        assert generated == closures == wanted
    [action] = icarus.loads("(create-concepts ((g ?a) :percepts ((p ?a a ?b))))"
                            "(create-skills ((g ?a) :actions ((*do (< 1 0 (round ?a))))))").skills[0].actions
    [expr] = action.args
    fast = codegen.generate_values([expr], {"?a": 0})
    with pytest.raises(EvalFailure):
        compile_expr(expr, {"?a": 0})([nan])
    assert fast([nan]) is None  # a failure: the caller asks the closure, which says why
    assert fast([2]) == (None,) == (compile_expr(expr, {"?a": 0})([2]),)  # 1 < 0: nil


def test_a_check_is_left_out_only_where_python_raises_on_a_non_number():
    """A leaf that needs a number is checked only where Python would not raise on a symbol or nil
    in its place: two strings compare (``"red" < "t"``), add and are each other's max; an integer
    times a string repeats it; ``=`` and ``/=`` compare anything. Each clause below passes in
    Python for some pair of symbols without its checks; by hand, ICARUS fails every one of them
    for a symbol or nil (so only the all-number percept p3 gives beliefs), and the generated code
    agrees with the closures. Where Python raises (a comparison with a number, ``-``, ``abs``, a
    product with a float), no check is written at all."""
    tests = {
        "lt": "(< ?a ?b)", "not-lt": "(not (< ?a ?b))", "sum": "(not (null (+ ?a ?b)))",
        "max": "(not (null (max ?a ?b)))", "twice": "(not (null (* 2 ?a)))", "eq": "(not (= ?a ?b))",
        "ne": "(/= ?a ?b)", "chain": "(not (< ?c ?a ?b))", "min3": "(not (null (min ?a ?b ?c)))",
        "late": "(or (< 1 0 ?a) (> 1 0))", "product": "(not (null (* ?a ?b)))",
        "one": "(not (null (* ?a)))",
    }
    program = icarus.loads("(create-concepts " + "".join(
        f"(({name} ?x) :percepts ((p ?x a ?a b ?b c ?c)) :tests ({t}))" for name, t in tests.items()) + ")")
    percepts = [("p", "p1", {"a": "red", "b": "t", "c": "ab"}), ("p", "p2", {"a": "ab", "b": None, "c": "t"}),
                ("p", "p3", {"a": 1, "b": 5.0, "c": 0}), ("p", "p4", {"a": None, "b": None, "c": None}),
                ("p", "p5", {"a": 2, "b": "ab", "c": "t"})]
    generated, closures = run_both(program, percepts)
    assert generated == closures
    # by hand, p3 (a=1, b=5.0, c=0): 1 < 5.0, so not-lt is false, and so is chain (0 < 1 < 5.0);
    # the rest are true (1 /= 5.0, min 0 is not nil, 1 > 0 in late). p5 (a=2, b=ab, c=t): only
    # the three that read no symbol hold (2 * 2 = 4 in twice; 1 < 0 < 2 is false, 1 > 0 in late;
    # the product of 2 alone in one)
    assert sorted(lit for lit, _ in generated) == sorted(
        [(name, "p3") for name in ("lt", "sum", "max", "twice", "eq", "ne", "min3", "late", "product", "one")]
        + [("twice", "p5"), ("late", "p5"), ("one", "p5")])

    checks = {}
    for name, test in tests.items():
        one = icarus.loads(f"(create-concepts ((k ?x) :percepts ((p ?x a ?a b ?b c ?c)) :tests ({test})))")
        [source] = sources_of(one, percepts[2:3])
        checks[name] = source.count("not in _NUMS")
    assert checks == {"lt": 1, "not-lt": 1, "sum": 1, "max": 1, "twice": 1, "eq": 2, "ne": 2, "chain": 2,
                      "min3": 1, "late": 1, "product": 2, "one": 1}
    raising = icarus.loads("(create-concepts ((k ?x) :percepts ((p ?x a ?a b ?b c ?c))"
                           " :tests ((< (abs (- ?a ?b)) 2) (> (* 0.5 ?c) ?a) (< 40 (abs ?c) 140)"
                           " (< (+ (* ?a ?a) (* ?b ?b)) 9))))")
    [source] = sources_of(raising, percepts[2:3])
    assert "_NUMS" not in source
    generated, closures = run_both(raising, percepts + [("p", "p6", {"a": 1, "b": 2, "c": 90.0})])
    assert generated == closures == [(("k", "p6"), 1.0)]  # |1 - 2| < 2, 45 > 1, 40 < 90 < 140, 1 + 4 < 9


def test_a_one_statement_block_is_written_on_its_header_line():
    # by hand: the `if` and `except` blocks hold one simple statement each, the `for` block two
    lines = [(2, "for v1 in c0:"), (3, "if v1 is None:"), (4, "continue"), (3, "try:"), (4, "v2 = a0[K1]"),
             (4, "v3 = a0[K2]"), (3, "except _KeyError:"), (4, "continue"), (3, "K3(env)")]
    assert codegen._compact(lines) == [
        "        for v1 in c0:", "            if v1 is None: continue", "            try:",
        "                v2 = a0[K1]", "                v3 = a0[K2]", "            except _KeyError: continue",
        "            K3(env)"]


def test_compact_sources_compile_to_the_same_instructions_as_plain_ones():
    """Joining one-statement blocks to their headers changes only line numbers: over a driving
    agent's generated functions the instructions are the same but for NOPs (which only mark lines)
    and the jump offsets those shift."""
    import dis
    import sim
    from icarus.drive import Drive

    sources = []
    original = codegen.Source.function

    def record(source):
        sources.append(source)
        return original(source)
    codegen.Source.function = record
    try:
        with mode():
            drive = Drive(icarus.load(ROOT / "programs" / "driving.icr"), sim.load_scenario("default"))
            for _ in range(30):
                drive.cycle()
    finally:
        codegen.Source.function = original

    def instructions(text):
        factory = next(c for c in compile(text, "<t>", "exec").co_consts if hasattr(c, "co_code"))
        entry = next(c for c in factory.co_consts if hasattr(c, "co_code"))
        jumps = set(dis.hasjrel) | set(dis.hasjabs)
        return [(i.opname, None if i.opcode in jumps else i.argrepr) for i in dis.get_instructions(entry)
                if i.opname != "NOP"]
    assert len(sources) > 20
    joined = 0
    for source in sources:
        compact, plain = source.text(), source.text(compact=False)
        joined += plain.count("\n") - compact.count("\n")
        assert instructions(compact) == instructions(plain)
    assert joined > 5 * len(sources)  # most blocks here are one `continue` or one check (8.6 a source today)
