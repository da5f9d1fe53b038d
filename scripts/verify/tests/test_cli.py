"""The command-line program: exit codes, one-line errors, JSON reports, batch mode."""
import contextlib
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest


from tests import helpers as h
from sbmpo_verifier import plan_csv

import sbmpo_verify  # noqa: E402  (helpers put scripts/verify on sys.path)

PROGRAM = os.path.join(h.VERIFY_DIR, "sbmpo_verify.py")


def read(path):
    with open(path) as f:
        return f.read()


def data(name):
    return os.path.join(h.DATA, name)


class CliCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sbmpo-verify-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)

    def run_cli(self, *args):
        """Run main() in this process (fast); run_process() starts the real program."""
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = sbmpo_verify.main(list(args))
        return code, out.getvalue(), err.getvalue()

    def run_process(self, *args):
        p = subprocess.run([sys.executable, PROGRAM] + list(args), capture_output=True,
                           text=True, timeout=120)
        return p.returncode, p.stdout, p.stderr

    def assert_input_error(self, args, *words, process=False):
        code, out, err = (self.run_process if process else self.run_cli)(*args)
        self.assertEqual(code, 2, err)
        self.assertNotIn("Traceback", err)
        lines = err.strip().splitlines()
        self.assertEqual(len(lines), 1, err)
        for w in words:
            self.assertIn(w, lines[0])
        return lines[0]


class TestSingle(CliCase):
    def test_verified_with_json(self):
        out_json = self.path("r.json")
        code, out, err = self.run_process(data("minimal.yaml"), data("minimal.csv"),
                                          "--json", out_json)
        self.assertEqual(code, 0, err)
        self.assertEqual(err, "")
        self.assertIn("verified", out)
        with open(out_json) as f:
            rep = json.load(f)
        self.assertTrue(rep["verified"])
        for key in ("checks", "replay_deviation", "goal_error", "summary"):
            self.assertIn(key, rep)
        for name, c in rep["checks"].items():
            self.assertIn("pass", c, name)

    def test_failure_lines(self):
        rows = plan_csv.read_plan(data("minimal.csv"))
        rows[-1, 1] += 0.01
        h.write_csv(self.path("bad.csv"), rows)
        code, out, err = self.run_process(data("minimal.yaml"), self.path("bad.csv"),
                                          "--quiet")
        self.assertEqual(code, 1)
        self.assertEqual(out, "")
        lines = err.strip().splitlines()
        self.assertEqual(len(lines), 1)
        self.assertIn("FAIL replay", lines[0])
        self.assertIn("row %d" % (len(rows) - 1), lines[0])
        self.assertIn("0.01", lines[0])

    def test_no_goal_and_substeps(self):
        code, _, err = self.run_cli(data("no-solution.yaml"), data("no-solution.csv"))
        self.assertEqual(code, 1)
        self.assertIn("FAIL goal", err)
        code, _, err = self.run_cli(data("no-solution.yaml"), data("no-solution.csv"),
                                    "--no-goal", "--substeps-per-second", "8")
        self.assertEqual(code, 0, err)

    def test_applied_controls(self):
        rows = plan_csv.read_plan(data("minimal.csv"))
        rows[0, 14] = 1.05
        h.write_csv(self.path("applied.csv"), rows)
        code, _, err = self.run_cli(data("minimal.yaml"), self.path("applied.csv"), "--no-goal")
        self.assertEqual(code, 1)
        self.assertIn("FAIL controls", err)
        code, _, err = self.run_cli(data("minimal.yaml"), self.path("applied.csv"), "--no-goal",
                                    "--applied-controls")
        self.assertNotIn("FAIL controls", err)


class TestBadInput(CliCase):
    def csv_text(self):
        return read(data("minimal.csv"))

    def test_usage(self):
        self.assert_input_error([], "usage", process=True)
        self.assert_input_error([data("minimal.yaml")], "usage")
        self.assert_input_error([data("minimal.yaml"), data("minimal.csv"), "--bogus"],
                                "usage")
        self.assert_input_error([data("minimal.yaml"), data("minimal.csv"),
                                 "--substeps-per-second", "0"], "substeps")

    def test_missing_files(self):
        self.assert_input_error([self.path("nope.yaml"), data("minimal.csv")], "nope.yaml",
                                process=True)
        self.assert_input_error([data("minimal.yaml"), self.path("nope.csv")], "nope.csv")

    def test_malformed_csv(self):
        text = self.csv_text().splitlines()
        cases = {
            "header.csv": ["t,x,y,z"] + text[1:],
            "fields.csv": text[:3] + [text[3] + ",1"] + text[4:],
            "nan.csv": text[:2] + [text[2].replace(text[2].split(",")[4], "nan", 1)] + text[3:],
            "word.csv": text[:2] + ["abc" + text[2][text[2].index(","):]] + text[3:],
            "empty.csv": [],
            "onlyheader.csv": text[:1],
        }
        expect = {"header.csv": "header", "fields.csv": "line 4", "nan.csv": "line 3",
                  "word.csv": "line 3", "empty.csv": "empty", "onlyheader.csv": "no data"}
        for name, lines in cases.items():
            p = self.write(name, "\n".join(lines) + ("\n" if lines else ""))
            self.assert_input_error([data("minimal.yaml"), p], name, expect[name])

    def test_bad_scenarios(self):
        good = read(data("minimal.yaml"))
        cases = {
            "kind.yaml": (good + "obstacles:\n  - torus: {center: [0, 0, 0], radius: 1}\n",
                          "unknown obstacle kind"),
            "syntax.yaml": ("start: {position: [0, 0\n", "YAML syntax error"),
            "radius.yaml": (good + "obstacles:\n  - sphere: {center: [0, 0, 0], radius: -1}\n",
                            "radius"),
            "vector.yaml": ("start: {position: [0, 0]}\ngoal: {position: [0, 0, 0]}\n",
                            "start.position"),
            "nanpos.yaml": ("start: {position: [0, .nan, 0]}\ngoal: {position: [0, 0, 0]}\n",
                            "finite"),
            "nogoal.yaml": ("start: {position: [0, 0, 0]}\n", "goal"),
            "mesh.yaml": (good + "obstacles:\n  - mesh: {file: missing.stl}\n", "missing.stl"),
            "dyn.yaml": (good + "dynamics: {model: kepler}\n", "dynamics.model"),
            "port.yaml": (good + "approach: {cone: {half_angle_deg: 10, range_m: 5}}\n",
                          "approach.port"),
            "list.yaml": ("- 1\n- 2\n", "mapping"),
        }
        for name, (text, word) in cases.items():
            p = self.write(name, text)
            self.assert_input_error([p, data("minimal.csv")], name, word)

    def test_unknown_keys_are_ignored(self):
        good = read(data("minimal.yaml"))
        p = self.write("extra.yaml", good + "future_key: {a: 1}\nplanner: {brand_new: 3}\n")
        code, _, err = self.run_cli(p, data("minimal.csv"))
        self.assertEqual(code, 0, err)

    def test_unwritable_json(self):
        self.assert_input_error([data("minimal.yaml"), data("minimal.csv"), "--json",
                                 self.path("no/such/dir/r.json")], "r.json")


class TestBatch(CliCase):
    def test_batch(self):
        rows = plan_csv.read_plan(data("minimal.csv"))
        rows[3, 15] = 2.0
        h.write_csv(self.path("bad.csv"), rows)
        pairs = self.write("pairs.txt", "# comment\n\n%s %s\n'%s' \"%s\"\n%s %s\n" % (
            data("minimal.yaml"), data("minimal.csv"),
            data("docking-box-target.yaml"), data("docking-box-target.csv"),
            data("minimal.yaml"), self.path("bad.csv")))
        out_json = self.path("batch.json")
        code, out, err = self.run_cli("--batch", pairs, "--json", out_json)
        self.assertEqual(code, 1, err)
        self.assertIn("2/3 plans verified", out)
        self.assertIn("bad.csv: FAIL controls", err)
        with open(out_json) as f:
            reps = json.load(f)
        self.assertEqual([r["verified"] for r in reps], [True, True, False])

    def test_batch_with_invalid_pair(self):
        pairs = self.write("pairs.txt", "%s %s\n%s %s\n" % (
            data("minimal.yaml"), self.path("missing.csv"), data("minimal.yaml"),
            data("minimal.csv")))
        out_json = self.path("batch.json")
        code, out, err = self.run_cli("--batch", pairs, "--json", out_json, "--quiet")
        self.assertEqual(code, 2)
        self.assertIn("missing.csv", err)
        with open(out_json) as f:
            reps = json.load(f)
        self.assertIn("error", reps[0])
        self.assertTrue(reps[1]["verified"])

    def test_bad_pairs_file(self):
        self.assert_input_error(["--batch", self.path("none.txt")], "none.txt")
        p = self.write("one.txt", "only_one_field\n")
        self.assert_input_error(["--batch", p], "line 1")
        self.assert_input_error(["--batch", p, data("minimal.yaml")], "usage")


class TestImport(unittest.TestCase):
    def test_api_from_the_program_module(self):
        import importlib
        mod = importlib.import_module("sbmpo_verify")
        rep = mod.verify(data("minimal.yaml"), data("minimal.csv"))
        self.assertTrue(rep["verified"])
        self.assertTrue(issubclass(mod.InputError, ValueError))


if __name__ == "__main__":
    unittest.main()
