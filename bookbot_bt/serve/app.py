"""The ASGI app of the remote-browsing service: the JSON API, the live stream, the pages.

`create_app(service, operator_token)` gives a FastAPI app over a started `Service`; the
contract is in docs/serve.md. Handlers that touch the store or wait on the robot are
plain functions (FastAPI runs them in its thread pool), so the event loop stays free for
the live streams.
"""

from __future__ import annotations

from pathlib import Path as FilePath
from typing import Annotated, Any

from fastapi import FastAPI, Path, Query, Request, Response
from fastapi.responses import FileResponse, JSONResponse, StreamingResponse
from fastapi.staticfiles import StaticFiles

from bookbot_bt.serve import auth
from bookbot_bt.serve.bodies import ClickRequest, SessionRequest, parse_json, request_body, validate
from bookbot_bt.serve.events import stream
from bookbot_bt.serve.limits import BodyLimit
from bookbot_bt.serve.render import map_json, request_json
from bookbot_bt.serve.service import Service, ServiceError

STATIC = FilePath(__file__).with_name("static")

#: An id in a path: a positive SQLite integer (anything else is 422).
Id = Annotated[int, Path(ge=1, le=2**63 - 1)]

#: Longest search text (characters) and the page size limits of the catalogue.
MAX_QUERY_CHARS = 200
MAX_LIMIT = 100


def create_app(service: Service, operator_token: str) -> Any:
    """The app (wrapped in the 16 KiB body limit) over a started ``service``."""
    app = FastAPI(
        title="bookbot",
        version="1",
        docs_url=None,  # Swagger's page loads scripts from a CDN: refused by the CSP
        redoc_url=None,
        openapi_url="/api/openapi.json",
    )
    store = service.store

    @app.exception_handler(ServiceError)
    def refused(_request: Request, error: ServiceError) -> JSONResponse:
        return JSONResponse({"detail": error.message}, status_code=error.status)

    def viewer(request: Request) -> str | None:
        session = auth.session_of(store, request)
        return session.reader if session is not None else None

    # --- readers ----------------------------------------------------------------------
    @app.post("/api/session")
    async def start_session(request: Request, response: Response) -> dict[str, str]:
        body = validate(SessionRequest, parse_json(await request.body(), empty_ok=True))
        token, session = auth.new_session(store, body.name)
        response.set_cookie(
            auth.COOKIE, token, httponly=True, samesite="strict", path="/", max_age=30 * 86400
        )
        return {"reader": session.reader, "csrf": session.csrf}

    @app.get("/api/catalogue")
    def catalogue(
        q: Annotated[str, Query(max_length=MAX_QUERY_CHARS)] = "",
        limit: Annotated[int, Query(ge=1, le=MAX_LIMIT)] = 20,
        offset: Annotated[int, Query(ge=0, le=10**9)] = 0,
    ) -> dict[str, Any]:
        total, entries = store.search(q.strip(), limit, offset)
        return {"total": total, "items": [entry.as_json() for entry in entries]}

    @app.post("/api/requests", status_code=201)
    async def new_request(request: Request) -> dict[str, Any]:
        session = auth.reader(store, request, changes=True)
        body = request_body(await request.body())
        if isinstance(body, ClickRequest):
            made = service.request_click(
                session.reader, body.shelf, body.board, body.view, body.column_px
            )
        else:
            made = service.request_book(session.reader, body.book_id)
        return request_json(made, session.reader, positions=store.queue_positions())

    @app.get("/api/requests")
    def queue(request: Request) -> dict[str, Any]:
        operator = auth.is_operator(operator_token, request)
        who = viewer(request)
        positions = store.queue_positions()
        items = [
            request_json(r, who, operator=operator, positions=positions) for r in store.requests()
        ]
        return {"items": items}

    @app.get("/api/requests/{request_id}")
    def one_request(request_id: Id, request: Request) -> dict[str, Any]:
        found = store.request(request_id)
        if found is None:
            raise ServiceError(404, f"no request {request_id}")
        operator = auth.is_operator(operator_token, request)
        return request_json(
            found, viewer(request), operator=operator, positions=store.queue_positions()
        )

    @app.delete("/api/requests/{request_id}")
    def cancel(request_id: Id, request: Request) -> dict[str, Any]:
        if auth.is_operator(operator_token, request):
            done = service.cancel(request_id, None, operator=True)
            return request_json(done, None, operator=True)
        session = auth.reader(store, request, changes=True)
        done = service.cancel(request_id, session.reader)
        return request_json(done, session.reader, positions=store.queue_positions())

    # --- the robot --------------------------------------------------------------------
    @app.get("/api/robot")
    def robot() -> dict[str, Any]:
        return service.robot_json()

    @app.post("/api/robot/halt")
    def halt(request: Request) -> dict[str, Any]:
        auth.operator(operator_token, request)
        return service.halt("halted by the operator")

    @app.post("/api/robot/resume")
    def resume(request: Request) -> dict[str, Any]:
        auth.operator(operator_token, request)
        return service.resume()

    @app.get("/api/views/latest")
    def latest_view() -> dict[str, Any]:
        view = service.latest_view()
        if view is None:
            raise ServiceError(404, "no shelf view yet: the robot has not scanned a shelf")
        return service.view_json(view)

    @app.get("/api/views/{view_id}.png")
    def view_image(view_id: Id) -> Response:
        view = service.view(view_id)
        if view is None:
            raise ServiceError(404, f"no view {view_id} (views kept: {service.kept_views()})")
        return Response(view.png, media_type="image/png", headers={"Cache-Control": "max-age=3600"})

    @app.get("/api/map")
    def floor_plan() -> dict[str, Any]:
        return map_json(service.library)

    @app.get("/api/events")
    async def events(request: Request) -> StreamingResponse:
        who = viewer(request)
        return StreamingResponse(
            stream(service, who),
            media_type="text/event-stream",
            headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"},
        )

    # --- the pages --------------------------------------------------------------------
    @app.get("/", include_in_schema=False)
    def index() -> FileResponse:
        return FileResponse(STATIC / "index.html")

    @app.get("/operator", include_in_schema=False)
    def operator_page() -> FileResponse:
        return FileResponse(STATIC / "operator.html")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")
    return BodyLimit(app)
