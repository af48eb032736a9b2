"""The harness itself: gates, baseline comparison, bless and the report can fail and do."""

import json

import pytest

from verification.vv import record


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    monkeypatch.setattr(record, "BASELINE_DIR", tmp_path / "baselines")
    monkeypatch.setattr(record, "REPO_ROOT", tmp_path)
    monkeypatch.setattr(record, "_cases", {})
    record.set_session_tiers({"quick"})
    record.set_current_test("t::x", "quick")
    return tmp_path


def test_gate_semantics(fresh):
    c = record.case("demo")
    assert c.gate("a", 1.0, "<=", 1.0)
    assert not c.gate("b", 1.0, "<", 1.0)
    assert not c.gate("nan", float("nan"), "<=", 1.0)  # NaN never passes
    with pytest.raises(ValueError):
        c.gate("c", 1.0, "=~", 1.0)


def test_missing_baseline_fails(fresh):
    record.case("demo").metric("err", 1.0, rtol=1e-6)
    with pytest.raises(AssertionError, match="missing"):
        record.check_baseline("demo")


def test_bless_then_drift_fails(fresh, monkeypatch, capsys):
    c = record.case("demo")
    c.metric("err", 1.0, rtol=1e-6)
    c.metric("steps", 100, rtol=0.0)
    c.metric("report_only", 5.0)  # no tolerance: not a baseline
    monkeypatch.setenv("INCHM_VV_BLESS", "1")
    record.check_baseline("demo")
    stored = json.loads((fresh / "baselines" / "quick" / "demo.json").read_text())
    assert set(stored["metrics"]) == {"err", "steps"}
    assert "revision" in stored["provenance"]
    assert "err: None -> 1.0" in capsys.readouterr().out
    monkeypatch.delenv("INCHM_VV_BLESS")
    record.check_baseline("demo")  # unchanged: passes
    c.metric("err", 1.0 + 2e-6, rtol=1e-6)
    with pytest.raises(AssertionError, match="err drifted"):
        record.check_baseline("demo")
    c.metric("err", 1.0, rtol=1e-6)
    c.metric("steps", 101, rtol=0.0)
    with pytest.raises(AssertionError, match="steps drifted"):
        record.check_baseline("demo")


def test_unmeasured_baseline_metric_fails(fresh, monkeypatch):
    c = record.case("demo")
    c.metric("a", 1.0, rtol=1e-6)
    c.metric("b", 2.0, rtol=1e-6)
    monkeypatch.setenv("INCHM_VV_BLESS", "1")
    record.check_baseline("demo")
    monkeypatch.delenv("INCHM_VV_BLESS")
    del c._metrics["b"]
    with pytest.raises(AssertionError, match="not measured"):
        record.check_baseline("demo")


def test_bless_refuses_failed_gates(fresh, monkeypatch):
    c = record.case("demo")
    c.metric("a", 1.0, rtol=1e-6)
    c.gate("bad", 2.0, "<=", 1.0)
    monkeypatch.setenv("INCHM_VV_BLESS", "1")
    with pytest.raises(AssertionError, match="gates failed"):
        record.check_baseline("demo")


def test_report_from_records(fresh):
    from verification.vv.report import write_report
    c = record.case("demo")
    c.metric("a", 1.0, rtol=1e-6)
    c.gate("g", 0.5, "<=", 1.0, "a gate")
    c.series("conv", [0.1, 0.05, 0.025], [1e-2, 2.5e-3, 6.25e-4], "h", "err", "convergence")
    c.series("wp", [1.0, 8.0, 64.0], [1e-2, 2.5e-3, 6.25e-4], "s", "err", "work_precision")
    c.profile("p", [0, 1, 2], [1, 2, 3], [1, 2, 3.1])
    assert c._series["conv"].slope == pytest.approx(2.0)
    results = fresh / "results"
    record.write_results(results)
    (results / "session.json").write_text(json.dumps({
        "revision": "abc", "machine": {"cpu": "x", "cores": 2, "system": "s", "python": "3"},
        "tiers": ["quick"], "started": "now", "wall_seconds": 1.0, "exit_status": 1,
        "tests": {"verification/demo/test_demo.py::test_x": {"outcome": "failed",
                                                             "duration": 0.1, "reason": "boom"}}}))
    index = write_report(results, fresh / "report", "quick")
    page = index.read_text()
    assert "Verdict: FAIL" in page and "boom" in page and "figures/demo_convergence.png" in page
    assert (fresh / "report" / "index.md").read_text().count("| g |") == 2  # summary + case


def test_report_summary_contents_and_folds(fresh):
    """The report opens with a summary row per case (its headline gate, its verdict, a link to
    its section), a table of contents, and folds each case's gates."""
    from verification.vv.report import write_report
    c = record.case("demo")
    c.gate("first", 0.5, "<=", 1.0, "an ordinary gate")
    c.gate("the claim", 2.0, "<=", 1.0, "the headline gate, failed", headline=True)
    results = fresh / "results"
    record.write_results(results)
    (results / "session.json").write_text(json.dumps({
        "revision": "abc", "machine": {"cpu": "x", "cores": 2, "system": "s", "python": "3"},
        "tiers": ["quick"], "started": "now", "wall_seconds": 1.0, "exit_status": 1,
        "tests": {"verification/demo/test_demo.py::test_x": {"outcome": "passed", "duration": 0.1,
                                                             "reason": ""}}}))
    md = (write_report(results, fresh / "report", "quick").parent / "index.md").read_text()
    summary = md[md.index("## Summary"):md.index("## Contents")]
    assert "[demo](#case-demo)" in summary and "the claim: 2 <= 1" in summary and "| fail |" in summary
    assert "first: 0.5" not in summary  # a marked headline replaces the first gate
    assert "Failed gates" in summary
    assert '<a id="case-demo"></a>' in md and "- [Case: demo](#case-demo)" in md
    section = md[md.index("## Case: demo"):md.index("## Appendix")]
    assert "<details><summary>Gates: 1 of 2 hold</summary>" in section
    assert md.index("## Summary") < md.index("## Case: demo") < md.index("## Appendix: every gate")
