"""ahqp.hlsp against `ahqp hlsp solve`: every shipped problem, the error messages, the Solver."""

import glob
import json
import os
import tempfile
import unittest

import numpy as np

import ahqp
from ahqp_test_env import PROBLEMS, cli


def problem_files():
    files = sorted(glob.glob(os.path.join(PROBLEMS, "*.json")))
    if not files:
        raise unittest.SkipTest(f"no hlsp problems in {PROBLEMS}")
    return files


def cli_solve(path):
    code, out, err = cli("hlsp", "solve", path, check=False)
    return code, (json.loads(out) if code == 0 else None), err.strip()


class ShippedProblems(unittest.TestCase):
    def test_every_problem_agrees_with_the_cli(self):
        files = problem_files()
        for path in files:
            with self.subTest(problem=os.path.basename(path)):
                code, expected, err = cli_solve(path)
                self.assertEqual(code, 0, err)
                with open(path) as f:
                    problem = json.load(f)
                for got in (ahqp.hlsp.solve_file(path), ahqp.hlsp.solve(problem)):
                    self.assertEqual(got["status"], expected["status"])
                    self.assertEqual(got["x"].shape, (len(expected["x"]),))
                    np.testing.assert_allclose(got["x"], expected["x"], rtol=0, atol=1e-9)
                    np.testing.assert_allclose(got["violation"], expected["violation"], rtol=0,
                                               atol=1e-9)
                    self.assertEqual(got["iterations"], expected["iterations"])
                    self.assertEqual(set(got), set(expected))
                    self.assertEqual(len(got["levels"]), len(expected["levels"]))
                    for a, b in zip(got["levels"], expected["levels"]):
                        self.assertEqual(a["name"], b["name"])
                        self.assertEqual(a["active_rows"], b["active_rows"])
                        self.assertEqual(a["rank"], b["rank"])
                        self.assertEqual(a["iterations"], b["iterations"])
                        self.assertAlmostEqual(a["violation"], b["violation"], delta=1e-9)
        self.assertGreater(len(files), 100)

    def test_numpy_arrays_give_the_same_solution_as_lists(self):
        path = os.path.join(PROBLEMS, "panda-tick-003.json")
        with open(path) as f:
            problem = json.load(f)
        as_numpy = dict(problem)
        as_numpy["levels"] = []
        for level in problem["levels"]:
            level = dict(level)
            n = problem["n"]
            for key in ("A", "C"):
                level[key] = np.array(level[key], dtype=float).reshape(-1, n)
            level["b"] = np.array(level["b"], dtype=float)
            as_numpy["levels"].append(level)
        a = ahqp.hlsp.solve(problem)
        b = ahqp.hlsp.solve(as_numpy)
        np.testing.assert_array_equal(a["x"], b["x"])


class Errors(unittest.TestCase):
    """A bad problem raises HlspError with the message `ahqp hlsp solve` prints after its prefix."""

    def bad_problems(self):
        good = {"format": "hlsp-v1", "n": 2, "levels": [
            {"name": "box", "C": [[1, 0], [1, 1]], "lower": [-1, None], "upper": [1, 2]},
            {"name": "task", "A": [[1, 1]], "b": [3]}]}

        def edit(f):
            p = json.loads(json.dumps(good))
            f(p)
            return p

        return {
            "short_row": edit(lambda p: p["levels"][1]["A"].__setitem__(0, [1])),
            "b_length": edit(lambda p: p["levels"][1].__setitem__("b", [3, 4])),
            "lower_above_upper": edit(lambda p: p["levels"][0].__setitem__("lower", [2, None])),
            "format": edit(lambda p: p.__setitem__("format", "hlsp-v2")),
            "no_n": edit(lambda p: p.pop("n")),
            "n_zero": edit(lambda p: p.__setitem__("n", 0)),
            "string_entry": edit(lambda p: p["levels"][1]["A"][0].__setitem__(1, "x")),
            "nan": edit(lambda p: p["levels"][1]["b"].__setitem__(0, float("nan"))),
            "levels_not_list": edit(lambda p: p.__setitem__("levels", {"a": 1})),
            "negative_damping": edit(lambda p: p["levels"][1].__setitem__("damping", -1)),
        }

    def test_messages_match_the_cli(self):
        with tempfile.TemporaryDirectory() as folder:
            for name, problem in self.bad_problems().items():
                with self.subTest(case=name):
                    path = os.path.join(folder, name + ".json")
                    with open(path, "w") as f:
                        json.dump(problem, f)
                    code, _, err = cli_solve(path)
                    self.assertEqual(code, 1)
                    prefix = "ahqp hlsp solve: "
                    self.assertTrue(err.startswith(prefix), err)
                    expected = err[len(prefix):]
                    with self.assertRaises(ahqp.hlsp.HlspError) as raised:
                        ahqp.hlsp.solve_file(path)
                    self.assertEqual(str(raised.exception), expected)
                    # From the dict the source name takes the file's place.
                    if name != "nan":  # the JSON text differs, so the column does too
                        with self.assertRaises(ahqp.hlsp.HlspError) as raised:
                            ahqp.hlsp.solve(problem, source=name + ".json")
                        self.assertEqual(str(raised.exception), expected)
                    else:
                        with self.assertRaisesRegex(ahqp.hlsp.HlspError, "NaN and Infinity"):
                            ahqp.hlsp.solve(problem)
                    self.assertIsInstance(raised.exception, ValueError)

    def test_missing_file(self):
        code, _, err = cli_solve("/nonexistent/p.json")
        self.assertEqual(code, 1)
        with self.assertRaises(ahqp.hlsp.HlspError) as raised:
            ahqp.hlsp.solve_file("/nonexistent/p.json")
        self.assertEqual(str(raised.exception), err[len("ahqp hlsp solve: "):])

    def test_a_non_json_value_is_a_type_error(self):
        with self.assertRaises(TypeError):
            ahqp.hlsp.solve({"format": "hlsp-v1", "n": 1, "levels": [{"A": [[object()]]}]})


class SolverObject(unittest.TestCase):
    def test_views_write_into_the_problem_and_warm_start(self):
        path = os.path.join(PROBLEMS, "panda-tick-005.json")
        with open(path) as f:
            data = json.load(f)
        problem = ahqp.hlsp.Problem.from_file(path)
        self.assertEqual(problem.num_variables, data["n"])
        solver = ahqp.hlsp.Solver(problem)
        first = solver.solve(problem)
        np.testing.assert_allclose(first["x"], ahqp.hlsp.solve(data)["x"], atol=1e-12, rtol=0)
        # Perturb the right-hand side of every equality level through the views, then compare
        # with a cold solve of the same change made in the dict.
        rng = np.random.default_rng(5)
        for k in range(len(problem)):
            level = problem[k]
            b = level.b
            if b.size:
                delta = 1e-3 * rng.standard_normal(b.size)
                b += delta
                entries = data["levels"][k]["b"]
                data["levels"][k]["b"] = [v + d for v, d in zip(entries, delta)]
        again = solver.solve(problem)
        cold = ahqp.hlsp.solve(data)
        np.testing.assert_allclose(again["x"], cold["x"], atol=1e-9, rtol=0)
        np.testing.assert_allclose(solver.x, again["x"], atol=0, rtol=0)
        self.assertFalse(solver.x.flags.writeable)

    def test_the_warm_start_is_kept_between_solves(self):
        # A warm-started solve of the problem just solved starts from its active set: no
        # active-set changes; a reset, or a solver without warm start, pays them again.
        path = os.path.join(PROBLEMS, "panda-tick-000.json")
        problem = ahqp.hlsp.Problem.from_file(path)
        solver = ahqp.hlsp.Solver(problem)
        first = solver.solve(problem)
        self.assertGreater(first["iterations"], 0)
        again = solver.solve(problem)
        self.assertEqual(again["iterations"], 0)
        np.testing.assert_allclose(again["x"], first["x"], atol=1e-12, rtol=0)
        solver.reset_warm_start()
        self.assertEqual(solver.solve(problem)["iterations"], first["iterations"])
        cold = ahqp.hlsp.Solver(problem, warm_start=False)
        cold.solve(problem)
        self.assertEqual(cold.solve(problem)["iterations"], first["iterations"])
        self.assertFalse(cold.settings["warm_start"])

    def test_views_share_memory(self):
        problem = ahqp.hlsp.Problem(3, [(2, 1, 1)])
        level = problem[0]
        level.set_rows(A=np.eye(3)[:2], b=[1.0, 2.0], C=[[1.0, 1.0, 1.0]], upper=[1.0],
                       bound_index=[2], bound_lower=[0.5])
        A = level.A
        self.assertEqual(A.shape, (2, 3))
        A[1, 1] = 4.0
        self.assertEqual(level.A[1, 1], 4.0)
        self.assertTrue(np.shares_memory(level.A, A))
        result = ahqp.hlsp.Solver(problem).solve(problem)
        # The same level written as an hlsp-v1 dict (the bound as a C row) and read by the parser.
        same = {"format": "hlsp-v1", "n": 3, "levels": [
            {"A": [[1, 0, 0], [0, 4, 0]], "b": [1, 2], "C": [[1, 1, 1], [0, 0, 1]],
             "lower": [None, 0.5], "upper": [1, None]}]}
        np.testing.assert_allclose(result["x"], ahqp.hlsp.solve(same)["x"], atol=1e-12, rtol=0)

    def test_invalid_problem_raises(self):
        problem = ahqp.hlsp.Problem(2, [(1, 0, 0)])
        problem[0].set_rows(A=[[1.0, np.nan]], b=[0.0])
        with self.assertRaisesRegex(ahqp.hlsp.HlspError, "non-finite value in levels\\[0\\]"):
            ahqp.hlsp.Solver(problem).solve(problem)
        with self.assertRaises(ValueError):
            problem[0].set_rows(A=np.ones((2, 2)), b=[0.0, 0.0])  # above the capacity
        with self.assertRaises(TypeError):
            ahqp.hlsp.Solver(problem, no_such_setting=1)


class KeptFactorisation(unittest.TestCase):
    """HlspSettings::keep_factorisation and LevelReport::kept_factorisation through the module:
    warm-started ticks of a shipped sequence, with the setting on and off, against the ticks'
    reference solutions (agreed by independent solvers) and the CLI's report of the same tick."""

    def ticks(self, count):
        path = os.path.join(PROBLEMS, "sequences", "scaling-n60.json")
        with open(path) as f:
            sequence = json.load(f)
        return [dict(tick, format="hlsp-v1", n=sequence["n"]) for tick in sequence["ticks"][:count]]

    def test_the_setting_turns_the_kept_factorisation_off_and_the_report_says_so(self):
        ticks = self.ticks(8)
        first = ahqp.hlsp.Problem.from_dict(ticks[0])
        kept = ahqp.hlsp.Solver(first)
        plain = ahqp.hlsp.Solver(first, keep_factorisation=False)
        self.assertTrue(kept.settings["keep_factorisation"])
        self.assertFalse(plain.settings["keep_factorisation"])
        kept_levels = 0
        for tick in ticks:
            a, b = kept.solve(tick), plain.solve(tick)
            reference = np.array(tick["reference"]["x"])
            scale = max(1.0, np.abs(reference).max())
            for result in (a, b):
                self.assertEqual(result["status"], "optimal")
                np.testing.assert_allclose(result["x"], reference, rtol=0, atol=1e-8 * scale)
                for level in result["levels"]:
                    self.assertIsInstance(level["kept_factorisation"], bool)
                    self.assertIsInstance(level["restarted_cold"], bool)
            self.assertFalse(any(level["kept_factorisation"] for level in b["levels"]))
            # Level 0 has no level above it to keep a factorisation from.
            self.assertFalse(a["levels"][0]["kept_factorisation"])
            kept_levels += sum(level["kept_factorisation"] for level in a["levels"])
        # The soft-inequality level fixes two rows, so the last level starts from the kept
        # factorisation on the warm ticks (docs/solver.md, "Kept factorisation").
        self.assertGreater(kept_levels, 0)
        # Turned off through the settings setter, the same solver stops keeping it.
        kept.settings = {"keep_factorisation": False}
        self.assertFalse(kept.settings["keep_factorisation"])
        again = kept.solve(ticks[-1])
        self.assertFalse(any(level["kept_factorisation"] for level in again["levels"]))
        np.testing.assert_allclose(again["x"], ticks[-1]["reference"]["x"], rtol=0, atol=1e-8 * scale)

    def test_a_cold_solve_reports_what_the_cli_reports(self):
        tick = self.ticks(1)[0]
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "tick.json")
            with open(path, "w") as f:
                json.dump(tick, f)
            code, expected, err = cli_solve(path)
            self.assertEqual(code, 0, err)
            got = ahqp.hlsp.solve_file(path)
        for a, b in zip(got["levels"], expected["levels"]):
            self.assertEqual(a["kept_factorisation"], b["kept_factorisation"])
            self.assertEqual(a["restarted_cold"], b["restarted_cold"])
            self.assertFalse(a["kept_factorisation"])  # a cold solve has nothing kept


if __name__ == "__main__":
    unittest.main()
