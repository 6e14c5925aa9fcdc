"""The JSON API through the ASGI app (httpx): every answer and every refusal of the contract."""

from __future__ import annotations

from collections.abc import Iterator

from fastapi.testclient import TestClient

from tests.serve.conftest import Api
from tests.serve.fakes import shelf_view
from tests.serve.waiting import wait_until


def _state(client: TestClient, request_id: int) -> str:
    state: str = client.get(f"/api/requests/{request_id}").json()["state"]
    return state


def test_session_sets_a_strict_httponly_cookie_and_returns_reader_and_csrf(api: Api) -> None:
    client = TestClient(api.app)
    answer = client.post("/api/session")
    assert answer.status_code == 200
    body = answer.json()
    assert set(body) == {"reader", "csrf"} and body["reader"] and len(body["csrf"]) >= 20
    cookie = answer.headers["set-cookie"].lower()
    assert "httponly" in cookie and "samesite=strict" in cookie
    assert client.post("/api/session").json()["reader"] != body["reader"]


def test_catalogue_search_matches_title_author_or_call_number_in_any_case(api: Api) -> None:
    client, _ = api.reader()
    everything = client.get("/api/catalogue").json()
    assert everything["total"] == 4 and len(everything["items"]) == 4
    assert (
        client.get("/api/catalogue", params={"q": "OPTICS"}).json()["items"][0]["id"] == "B1-1-01"
    )
    assert client.get("/api/catalogue", params={"q": "berg"}).json()["total"] == 1
    assert client.get("/api/catalogue", params={"q": "qa77.2"}).json()["total"] == 1
    assert client.get("/api/catalogue", params={"q": "ÄRCHIVE"}).json()["total"] == 1
    # LIKE's wildcards are literal text here, and SQL in the query is only text.
    assert client.get("/api/catalogue", params={"q": "100%"}).json()["total"] == 1
    assert client.get("/api/catalogue", params={"q": "%"}).json()["total"] == 1
    assert client.get("/api/catalogue", params={"q": "_"}).json()["total"] == 1
    assert client.get("/api/catalogue", params={"q": "' OR 1=1 --"}).json()["total"] == 0
    page = client.get("/api/catalogue", params={"limit": 2, "offset": 3}).json()
    assert page["total"] == 4 and len(page["items"]) == 1
    item = page["items"][0]
    assert set(item) == {"id", "title", "author", "call_number", "shelf", "board", "position_m"}


def test_catalogue_refuses_bad_paging(api: Api) -> None:
    client, _ = api.reader()
    for params in ({"limit": 0}, {"limit": 101}, {"offset": -1}, {"limit": "x"}, {"q": "q" * 201}):
        assert client.get("/api/catalogue", params=params).status_code == 422, params


def test_a_request_for_a_book_is_queued_then_runs_then_is_delivered(api: Api) -> None:
    client, csrf = api.reader()
    answer = client.post(
        "/api/requests", json={"book_id": "B1-1-01"}, headers={"X-CSRF-Token": csrf}
    )
    assert answer.status_code == 201
    made = answer.json()
    assert made["state"] in ("queued", "running") and made["book_id"] == "B1-1-01"
    assert made["mine"] is True and made["title"] == "A History of Optics"
    wait_until(lambda: _state(client, made["id"]) == "running", what="running")
    job = api.robot.jobs[-1]
    assert (job.target.shelf, job.target.board, job.target.position_m) == ("B1", 1, 0.0)
    robot = client.get("/api/robot").json()
    assert robot["state"] == "busy" and robot["request"]["id"] == made["id"]
    assert robot["pose"] == {"x_m": 1.0, "y_m": 2.0, "theta_rad": 0.5}
    assert [node["name"] for node in robot["nodes"]] == ["Fetch book", "Drive to shelf"]
    api.robot.finish("delivered")
    wait_until(lambda: _state(client, made["id"]) == "delivered", what="delivered")
    done = client.get(f"/api/requests/{made['id']}").json()
    assert done["attempts"] == 1 and done["duration_clock_s"] == 30.0 and done["finished_at"]


def test_requests_queue_behind_the_running_one_in_order(api: Api) -> None:
    first, csrf1 = api.reader()
    second, csrf2 = api.reader()
    a = first.post("/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf1})
    wait_until(lambda: _state(first, a.json()["id"]) == "running")
    b = second.post("/api/requests", json={"book_id": "B1-1-01"}, headers={"X-CSRF-Token": csrf2})
    assert b.status_code == 201
    assert b.json()["state"] == "queued" and b.json()["queue_position"] == 1
    queue = second.get("/api/requests").json()["items"]
    assert [item["id"] for item in queue] == [a.json()["id"], b.json()["id"]]
    api.robot.finish("failed", "Grasp: missed")
    wait_until(lambda: _state(second, b.json()["id"]) == "running")
    assert first.get(f"/api/requests/{a.json()['id']}").json()["reason"] == "Grasp: missed"


def test_a_reader_cannot_see_others_names(api: Api) -> None:
    first, csrf1 = api.reader()
    second, _ = api.reader()
    made = first.post("/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf1})
    mine = first.get(f"/api/requests/{made.json()['id']}").json()
    theirs = second.get(f"/api/requests/{made.json()['id']}").json()
    assert mine["reader"] and mine["mine"] is True
    assert theirs["reader"] is None and theirs["mine"] is False
    assert all(item["reader"] is None for item in second.get("/api/requests").json()["items"])
    operator = TestClient(api.app).get("/api/requests", headers=api.operator).json()
    assert operator["items"][0]["reader"] == mine["reader"]


def test_refusals_401_without_session_and_403_without_csrf(api: Api) -> None:
    anonymous = TestClient(api.app)
    assert anonymous.post("/api/requests", json={"book_id": "B1-1-00"}).status_code == 401
    assert anonymous.delete("/api/requests/1").status_code == 401
    client, csrf = api.reader()
    assert client.post("/api/requests", json={"book_id": "B1-1-00"}).status_code == 403
    wrong = {"X-CSRF-Token": csrf + "x"}
    assert (
        client.post("/api/requests", json={"book_id": "B1-1-00"}, headers=wrong).status_code == 403
    )
    # A stolen CSRF token is no use without the session cookie that goes with it.
    other = TestClient(api.app)
    other.cookies.set("bookbot_session", "forged")
    refused = other.post(
        "/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf}
    )
    assert refused.status_code == 401
    made = client.post("/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf})
    assert client.delete(f"/api/requests/{made.json()['id']}").status_code == 403


def test_refusals_404_unknown_book_request_or_view(api: Api) -> None:
    client, csrf = api.reader()
    headers = {"X-CSRF-Token": csrf}
    assert (
        client.post("/api/requests", json={"book_id": "Z9-9-99"}, headers=headers).status_code
        == 404
    )
    assert client.get("/api/requests/999").status_code == 404
    assert client.delete("/api/requests/999", headers=headers).status_code == 404
    assert client.get("/api/views/latest").status_code == 404
    assert client.get("/api/views/1.png").status_code == 404
    click = {"shelf": "B1", "board": 1, "view": 1, "column_px": 20.0}
    assert client.post("/api/requests", json=click, headers=headers).status_code == 404


def test_refusals_422_malformed_bodies(api: Api) -> None:
    client, csrf = api.reader()
    headers = {"X-CSRF-Token": csrf, "Content-Type": "application/json"}
    bad_bodies = [
        b"not json",
        b"[1, 2]",
        b"{}",
        b'{"book_id": 7}',
        b'{"book_id": ""}',
        b'{"book_id": "' + b"x" * 65 + b'"}',
        b'{"book_id": "B1-1-00", "extra": 1}',
        b'{"shelf": "B1", "board": 1, "view": 1}',
        b'{"shelf": "B1", "board": -1, "view": 1, "column_px": 3}',
        b'{"shelf": "B1", "board": true, "view": 1, "column_px": 3}',
        b'{"shelf": "B1", "board": 1, "view": 1, "column_px": "3"}',
        b'{"shelf": "B1", "board": 1, "view": 1, "column_px": -3}',
        b'{"shelf": "B1", "board": 1, "view": 1.5, "column_px": 3}',
    ]
    for body in bad_bodies:
        answer = client.post("/api/requests", content=body, headers=headers)
        assert answer.status_code == 422, body
    assert client.get("/api/requests/abc").status_code == 422
    assert client.get(f"/api/requests/{2**64}").status_code == 422
    assert client.delete("/api/requests/0", headers={"X-CSRF-Token": csrf}).status_code == 422
    assert client.get("/api/views/-1.png").status_code in (404, 422)
    assert client.post("/api/session", content=b'{"name": 3}').status_code == 422


def test_refusal_429_past_three_open_requests(api: Api) -> None:
    client, csrf = api.reader()
    headers = {"X-CSRF-Token": csrf}
    made = [
        client.post("/api/requests", json={"book_id": "B1-1-00"}, headers=headers) for _ in range(3)
    ]
    assert [answer.status_code for answer in made] == [201, 201, 201]
    assert (
        client.post("/api/requests", json={"book_id": "B1-1-01"}, headers=headers).status_code
        == 429
    )
    other, other_csrf = api.reader()  # the limit is per reader
    answer = other.post(
        "/api/requests", json={"book_id": "B1-1-01"}, headers={"X-CSRF-Token": other_csrf}
    )
    assert answer.status_code == 201
    # An ended request frees a place.
    wait_until(lambda: api.robot.current is not None)
    api.robot.finish("delivered")
    wait_until(lambda: _state(client, made[0].json()["id"]) == "delivered")
    assert (
        client.post("/api/requests", json={"book_id": "B1-1-01"}, headers=headers).status_code
        == 201
    )


def test_refusal_413_for_bodies_over_16_kib(api: Api) -> None:
    client, csrf = api.reader()
    big = b'{"book_id": "' + b"x" * (16 * 1024) + b'"}'
    headers = {"X-CSRF-Token": csrf, "Content-Type": "application/json"}
    assert client.post("/api/requests", content=big, headers=headers).status_code == 413

    def chunks() -> Iterator[bytes]:
        yield b'{"book_id": "'
        for _ in range(20):
            yield b"x" * 1024
        yield b'"}'

    streamed = client.post("/api/requests", content=chunks(), headers=headers)
    assert streamed.status_code == 413
    assert client.get("/api/requests").json()["items"] == []


def test_cancel_a_queued_request_and_a_running_one(api: Api) -> None:
    client, csrf = api.reader()
    headers = {"X-CSRF-Token": csrf}
    running = client.post("/api/requests", json={"book_id": "B1-1-00"}, headers=headers).json()
    queued = client.post("/api/requests", json={"book_id": "B1-1-01"}, headers=headers).json()
    wait_until(lambda: _state(client, running["id"]) == "running")
    answer = client.delete(f"/api/requests/{queued['id']}", headers=headers)
    assert answer.status_code == 200 and answer.json()["state"] == "cancelled"
    answer = client.delete(f"/api/requests/{running['id']}", headers=headers)
    assert answer.status_code == 200 and answer.json()["state"] == "cancelled"
    assert api.robot.cancelled == [running["id"]]
    assert client.delete(f"/api/requests/{queued['id']}", headers=headers).status_code == 409


def test_halt_and_resume_are_for_the_operator_only(api: Api) -> None:
    client, csrf = api.reader()
    for path in ("/api/robot/halt", "/api/robot/resume"):
        assert client.post(path, headers={"X-CSRF-Token": csrf}).status_code == 401
        assert client.post(path, headers={"Authorization": "Bearer wrong"}).status_code == 401
        assert client.post(path, headers={"Authorization": TOKEN_WITHOUT_SCHEME}).status_code == 401
    made = client.post("/api/requests", json={"book_id": "B1-1-00"}, headers={"X-CSRF-Token": csrf})
    wait_until(lambda: _state(client, made.json()["id"]) == "running")
    halted = client.post("/api/robot/halt", headers=api.operator)
    assert halted.status_code == 200 and halted.json()["state"] == "halted"
    assert _state(client, made.json()["id"]) == "failed"
    queued = client.post(
        "/api/requests", json={"book_id": "B1-1-01"}, headers={"X-CSRF-Token": csrf}
    )
    assert queued.json()["state"] == "queued"  # nothing starts while halted
    resumed = client.post("/api/robot/resume", headers=api.operator)
    assert resumed.status_code == 200 and resumed.json()["state"] != "halted"
    wait_until(lambda: _state(client, queued.json()["id"]) == "running")


TOKEN_WITHOUT_SCHEME = "operator-token-for-tests-0123456789"


def test_a_click_on_the_latest_view_names_the_book_under_it(api: Api) -> None:
    api.robot.show(shelf_view(view_id=4))
    client, csrf = api.reader()
    view = client.get("/api/views/latest").json()
    assert view["view"] == 4 and view["image_url"] == "/api/views/4.png"
    assert (view["shelf"], view["board"]) == ("B1", 1)
    assert [(b["column_left"], b["column_right"]) for b in view["books"]] == [(10, 30), (50, 80)]
    assert [b["title_guess"] for b in view["books"]] == ["The Silent River", "A History of Optics"]
    image = client.get(view["image_url"])
    assert image.status_code == 200 and image.headers["content-type"] == "image/png"
    headers = {"X-CSRF-Token": csrf}
    click = {"shelf": "B1", "board": 1, "view": 4, "column_px": 66}
    made = client.post("/api/requests", json=click, headers=headers)
    assert made.status_code == 201
    assert made.json()["book_id"] == "B1-1-01" and made.json()["position_m"] == 0.0
    gap = {**click, "column_px": 40}
    assert client.post("/api/requests", json=gap, headers=headers).status_code == 404
    outside = {**click, "column_px": 100}
    assert client.post("/api/requests", json=outside, headers=headers).status_code == 422
    wrong_shelf = {**click, "shelf": "A1"}
    assert client.post("/api/requests", json=wrong_shelf, headers=headers).status_code == 422
    unknown = {**click, "view": 5}
    assert client.post("/api/requests", json=unknown, headers=headers).status_code == 404


def test_the_pages_and_the_map_are_served(api: Api) -> None:
    client = TestClient(api.app)
    page = client.get("/")
    assert page.status_code == 200 and "search-input" in page.text
    assert "default-src 'self'" in page.headers["content-security-policy"]
    assert "halt-button" in client.get("/operator").text
    assert client.get("/static/reader.js").status_code == 200
    plan = client.get("/api/map").json()
    assert {shelf["id"] for shelf in plan["shelves"]} >= {"A1", "B1", "C2"}
    assert "home" in plan["poses"]


def test_a_book_delivered_since_start_fails_a_later_request_for_it_without_moving(
    api: Api,
) -> None:
    client, csrf = api.reader()
    headers = {"X-CSRF-Token": csrf}
    first = client.post("/api/requests", json={"book_id": "B1-1-00"}, headers=headers).json()
    again = client.post("/api/requests", json={"book_id": "B1-1-00"}, headers=headers).json()
    other = client.post("/api/requests", json={"book_id": "B1-1-01"}, headers=headers).json()
    wait_until(lambda: _state(client, first["id"]) == "running")
    api.robot.finish("delivered")
    wait_until(lambda: _state(client, other["id"]) == "running")
    refused = client.get(f"/api/requests/{again['id']}").json()
    assert refused["state"] == "failed"
    assert refused["reason"] == f"on loan: delivered by request {first['id']}"
    assert [job.request_id for job in api.robot.jobs] == [first["id"], other["id"]]
