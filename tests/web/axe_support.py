"""axe-core (the npm package pinned by the repo's lockfile) run inside a page under test."""

from __future__ import annotations

from typing import Any

import pytest

from tests.web.web_support import REPO

AXE = REPO / "node_modules" / "axe-core" / "axe.min.js"


def axe_violations(page: Any, impacts: tuple[str, ...] = ("serious", "critical")) -> list[str]:
    """The page's axe-core violations of these impacts, one line each (rule: nodes).

    Injected through the DevTools protocol, so the page's own Content-Security-Policy
    stays as served; skipped with the reason when ``npm ci`` has not installed axe-core."""
    if not AXE.is_file():
        pytest.skip("axe-core is not installed: run `npm ci` at the repo root (needs node)")
    page.evaluate(AXE.read_text(encoding="utf-8"))
    found: list[dict[str, Any]] = page.evaluate(
        "async () => (await axe.run(document, {resultTypes: ['violations']})).violations"
        ".map(v => ({id: v.id, impact: v.impact, help: v.help,"
        " nodes: v.nodes.slice(0, 5).map(n => n.target.join(' '))}))"
    )
    return [
        f"{v['id']} ({v['impact']}): {v['help']} — {', '.join(v['nodes'])}"
        for v in found
        if v["impact"] in impacts
    ]
