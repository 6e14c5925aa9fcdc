"""Who is asking: readers by their session cookie and CSRF header, operators by a token.

A session is started by ``POST /api/session``: a random token goes to the browser in an
HttpOnly, SameSite=Strict cookie, and only its SHA-256 is stored. Every state-changing call
of a reader carries ``X-CSRF-Token`` with the token that call returned. The operator sends
``Authorization: Bearer TOKEN``. Tokens are compared in constant time.
"""

from __future__ import annotations

import hashlib
import hmac
import secrets
from pathlib import Path

from fastapi import Request

from bookbot_bt.errors import BookbotError
from bookbot_bt.serve.service import ServiceError
from bookbot_bt.serve.store import Session, Store

COOKIE = "bookbot_session"
CSRF_HEADER = "X-CSRF-Token"

#: Shortest operator token accepted from a file (characters).
MIN_TOKEN_CHARS = 16

#: Longest display name a reader may give (characters).
MAX_NAME_CHARS = 40


def token_hash(token: str) -> str:
    return hashlib.sha256(token.encode("utf-8", "replace")).hexdigest()


def new_session(store: Store, name: str = "") -> tuple[str, Session]:
    """A new reader: the cookie's token and the stored session."""
    token = secrets.token_urlsafe(32)
    session = Session(
        reader="r-" + secrets.token_hex(8), csrf=secrets.token_urlsafe(24), name=name.strip()
    )
    store.add_session(token_hash(token), session)
    return token, session


def session_of(store: Store, request: Request) -> Session | None:
    """The reader's session named by the request's cookie, if any."""
    token = request.cookies.get(COOKIE)
    if not token or len(token) > 256:
        return None
    return store.session(token_hash(token))


def reader(store: Store, request: Request, *, changes: bool) -> Session:
    """The session of a reader's call; a changing call must carry the CSRF header.

    Raises:
        ServiceError: 401 without a session, 403 without the right CSRF token.
    """
    session = session_of(store, request)
    if session is None:
        raise ServiceError(401, "no session: POST /api/session first")
    if changes:
        sent = request.headers.get(CSRF_HEADER, "")
        if not sent or not hmac.compare_digest(sent.encode(), session.csrf.encode()):
            raise ServiceError(403, f"missing or wrong {CSRF_HEADER} header")
    return session


def is_operator(token: str, request: Request) -> bool:
    """Whether the request carries the operator's bearer token."""
    scheme, _, sent = request.headers.get("Authorization", "").partition(" ")
    if scheme.lower() != "bearer" or not sent:
        return False
    return hmac.compare_digest(sent.strip().encode(), token.encode())


def operator(token: str, request: Request) -> None:
    """Raises ServiceError 401 unless the request carries the operator's token."""
    if not is_operator(token, request):
        raise ServiceError(401, "operator only: send Authorization: Bearer TOKEN")


def operator_token(path: str | Path | None) -> str:
    """The operator's token: read from ``path`` (first line), or a new random one.

    Raises:
        BookbotError: the file cannot be read or holds a token shorter than 16 characters.
    """
    if path is None:
        return secrets.token_urlsafe(24)
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise BookbotError(f"--operator-token-file {path}: cannot read it: {error}") from error
    token = lines[0].strip() if lines else ""
    if len(token) < MIN_TOKEN_CHARS or any(c.isspace() for c in token):
        raise BookbotError(
            f"--operator-token-file {path}:1: the token must be one line of at least"
            f" {MIN_TOKEN_CHARS} characters without spaces"
        )
    return token
