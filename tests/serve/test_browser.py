"""The pages in a real browser (Playwright driving Debian's chromium) over `bookbot serve`.

A reader searches a title, requests it and watches it reach ``delivered``; a second reader
clicks a book on the shelf image and is queued behind; the operator halts and resumes.
Screenshots are taken on the way; with BOOKBOT_SCREENSHOTS=DIR they are kept in DIR
(docs/ holds the ones docs/serve.md shows). Skipped only when no chromium is installed.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.serve.test_restart import serving

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--disable-sync",
    "--disable-quic",
]
TOKEN = "browser-test-operator-token-42"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None, reason="no chromium installed (apt-get install chromium)"),
]


@pytest.fixture
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield launched
        launched.close()


def _shoot(page: Any, name: str, folder: Path) -> None:
    page.screenshot(path=str(folder / name), full_page=True)
    keep = os.environ.get("BOOKBOT_SCREENSHOTS")
    if keep:
        shutil.copy(folder / name, Path(keep) / name)


def test_readers_request_books_and_the_operator_halts_and_resumes(
    browser: Any, tmp_path: Path
) -> None:
    token_file = tmp_path / "token"
    token_file.write_text(TOKEN + "\n")
    with serving(tmp_path / "serve.db", "--fast", "--operator-token-file", str(token_file)) as (
        _,
        url,
    ):
        first = browser.new_context(viewport={"width": 1280, "height": 900}).new_page()
        first.goto(url + "/")
        first.wait_for_selector("body[data-ready=yes]")
        first.wait_for_selector("#tree li[data-node-id]")  # the tree is shown before any run
        first.fill("#search-input", "distant lantern")
        first.click("#search-button")
        first.wait_for_selector(".result[data-book-id='B1-1-05']")
        first.click(".result[data-book-id='B1-1-05'] button.request")
        first.fill("#search-input", "winter lantern")
        first.click("#search-button")
        first.wait_for_selector(".result[data-book-id='B1-1-06']")
        first.click(".result[data-book-id='B1-1-06'] button.request")
        first.wait_for_selector("#my-requests li[data-state=running]", timeout=30_000)

        # A second reader, on a phone, clicks a book on the robot's picture of the shelf.
        phone = browser.new_context(
            viewport={"width": 390, "height": 844}, is_mobile=True, has_touch=True
        ).new_page()
        phone.goto(url + "/")
        phone.wait_for_selector("body[data-ready=yes]")
        phone.wait_for_selector("#view-image[data-view]", timeout=60_000)
        phone.wait_for_function("document.querySelector('#view-image').naturalWidth > 0")
        books = phone.locator(".view-book:not(.partial)")
        assert books.count() >= 2
        books.nth(books.count() // 2).click()
        mine = phone.locator("#my-requests li[data-request-id]")
        mine.first.wait_for()
        assert mine.first.get_attribute("data-state") == "queued"
        assert "in the queue" in mine.first.inner_text()
        overflow = phone.evaluate("document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 1, f"the page is {overflow} px wider than a phone's screen"
        _shoot(phone, "serve-phone.png", tmp_path)

        delivered = first.locator("#my-requests li[data-state=delivered]")
        delivered.first.wait_for(timeout=120_000)
        assert "Distant Lantern" in delivered.first.inner_text()
        first.wait_for_selector("#tree li[data-status=SUCCESS]")
        _shoot(first, "serve-reader.png", tmp_path)

        operator = browser.new_context(viewport={"width": 1280, "height": 900}).new_page()
        operator.goto(url + "/operator")
        operator.wait_for_selector("body[data-ready=yes]")
        operator.click("#halt-button")
        operator.wait_for_selector("#message[data-kind=error]")  # no token yet: refused
        operator.fill("#token-input", TOKEN)
        operator.click("#token-button")
        operator.wait_for_selector("#queue tbody tr td:has-text('r-')")  # readers shown
        operator.click("#halt-button")
        operator.wait_for_selector("#robot-state[data-state=halted]")
        first.wait_for_selector("#robot-state[data-state=halted]")  # every page sees it live
        _shoot(operator, "serve-operator.png", tmp_path)
        operator.click("#resume-button")
        operator.wait_for_selector("#robot-state:not([data-state=halted])")
        assert operator.locator("#queue tbody tr").count() == 3
