"""The JSON bodies a reader may send, validated by pydantic (422 on anything else).

Bodies are parsed inside the handlers, after the session and CSRF checks, so that a
caller without a session learns 401 and one without the CSRF header 403 whatever it sent.
"""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel, ConfigDict, Field, ValidationError

Text64 = Annotated[str, Field(strict=True, min_length=1, max_length=64)]


class BookRequest(BaseModel):
    """``{"book_id": ID}``: a catalogue entry."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    book_id: Text64


class ClickRequest(BaseModel):
    """``{"shelf": S, "board": B, "view": V, "column_px": C}``: a click on a shelf view."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    shelf: Annotated[str, Field(strict=True, min_length=1, max_length=32)]
    board: Annotated[int, Field(strict=True, ge=0, le=100)]
    view: Annotated[int, Field(strict=True, ge=0, le=2**53)]
    column_px: Annotated[float, Field(strict=True, ge=0.0, le=1e5, allow_inf_nan=False)]


class SessionRequest(BaseModel):
    """``{"name": NAME}`` (optional): the name the reader's own page shows."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    name: Annotated[str, Field(strict=True, max_length=40)] = ""


def parse_json(raw: bytes, *, empty_ok: bool = False) -> Any:
    """The JSON of a body; 422 (RequestValidationError) when it is not JSON."""
    if not raw.strip() and empty_ok:
        return {}
    try:
        return json.loads(raw)
    except (ValueError, UnicodeDecodeError) as error:
        raise RequestValidationError(
            [{"type": "json_invalid", "loc": ("body",), "msg": f"not JSON: {error}"}]
        ) from error


def validate(model: type[BaseModel], data: Any) -> Any:
    """``data`` as ``model``; 422 (RequestValidationError) naming each bad field."""
    try:
        return model.model_validate(data)
    except ValidationError as error:
        raise RequestValidationError(
            error.errors(include_url=False, include_input=False)
        ) from error


def request_body(raw: bytes) -> BookRequest | ClickRequest:
    """A new request's body: a book id or a click, nothing else."""
    data = parse_json(raw)
    if not isinstance(data, dict):
        raise RequestValidationError(
            [{"type": "dict_type", "loc": ("body",), "msg": "the body must be a JSON object"}]
        )
    if "book_id" in data:
        result: BookRequest = validate(BookRequest, data)
        return result
    click: ClickRequest = validate(ClickRequest, data)
    return click
