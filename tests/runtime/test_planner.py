"""The planner's order of the tests a binding is ready for (runtime/planner.py, order_ops)."""

import icarus
from icarus.runtime.inference import body_of
from icarus.runtime.planner import order_ops, shared_subexpressions


def test_ready_tests_run_cheapest_first_with_trigonometry_dear_and_shared_subexpressions_cheap():
    # Costs by hand (_size): (< (sin ?a) 0.5) = 1 + (5 + 1) + 1 = 8; (< (+ ?a ?b ?a) 3) =
    # 1 + (1 + 1 + 1 + 1) + 1 = 6; (< (* (- ?a ?b) (- ?a ?b)) 4) with (- ?a ?b) shared (a let,
    # read as 1) = 1 + (1 + 1 + 1) + 1 = 5. By node count alone the order would be the reverse.
    program = icarus.loads("""(create-concepts
      ((c ?x) :percepts ((p ?x a ?a b ?b))
              :tests ((< (sin ?a) 0.5) (< (+ ?a ?b ?a) 3) (< (* (- ?a ?b) (- ?a ?b)) 4))))""")
    body = body_of(program.concepts[0], 1.0)
    ops = order_ops(body, (), None, None, shared_subexpressions(body.tests))
    assert [(op.kind, str(op.node)) for op in ops] == [
        ("percept", "(p ?x a ?a b ?b)"),
        ("let", "(- ?a ?b)"),
        ("test", "(< (* (- ?a ?b) (- ?a ?b)) 4)"),
        ("test", "(< (+ ?a ?b ?a) 3)"),
        ("test", "(< (sin ?a) 0.5)"),
    ]
