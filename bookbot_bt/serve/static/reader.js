// The reader's page: search, the shelf view, my requests, the live tree and the map.
import { $, api, drawMap, el, live, say, showRobot } from "/static/common.js";

const PAGE = 20;
const requests = new Map(); // id -> request, as the server shows it to this reader
let session = null;
let search = { q: "", offset: 0 };

async function startSession() {
  const kept = sessionStorage.getItem("bookbot-session");
  if (kept) {
    session = JSON.parse(kept);
    return;
  }
  session = await api("POST", "/api/session", { body: {} });
  sessionStorage.setItem("bookbot-session", JSON.stringify(session));
}

// A changing call of a reader: with the CSRF header; a lost session is started again once.
async function change(method, path, body) {
  try {
    return await api(method, path, { body, headers: { "X-CSRF-Token": session.csrf } });
  } catch (error) {
    if (error.status !== 401 && error.status !== 403) throw error;
    sessionStorage.removeItem("bookbot-session");
    await startSession();
    return api(method, path, { body, headers: { "X-CSRF-Token": session.csrf } });
  }
}

// --- search ----------------------------------------------------------------------------
async function runSearch(more = false) {
  search = { q: $("#search-input").value.trim(), offset: more ? search.offset + PAGE : 0 };
  const query = new URLSearchParams({ q: search.q, limit: PAGE, offset: search.offset });
  const found = await api("GET", `/api/catalogue?${query}`);
  const list = $("#results");
  if (!more) list.replaceChildren();
  for (const book of found.items) {
    list.append(el("li", { class: "result", "data-book-id": book.id },
      el("div", { class: "book-title", text: book.title }),
      el("div", { class: "book-meta muted" },
        `${book.author} · ${book.call_number} · shelf ${book.shelf}, board ${book.board}`),
      el("button", { type: "button", class: "request", onclick: () => ask({ book_id: book.id }, book.title) }, "Request")));
  }
  const shown = Math.min(found.total, search.offset + found.items.length);
  $("#search-summary").textContent = found.total
    ? `${found.total} book${found.total === 1 ? "" : "s"} found, ${shown} shown`
    : "No book found.";
  $("#more-results").hidden = shown >= found.total;
}

async function ask(body, title) {
  try {
    const made = await change("POST", "/api/requests", body);
    requests.set(made.id, made);
    showRequests();
    say(`Requested “${made.title || title || "the book"}”: request ${made.id}, ${made.state}.`, "ok");
  } catch (error) {
    say(`Could not request it: ${error.message}`, "error");
  }
}

// --- the shelf view ------------------------------------------------------------------
function showView(view) {
  $("#view-empty").hidden = true;
  $("#view-frame").hidden = false;
  $("#view-caption").textContent = `(shelf ${view.shelf}, board ${view.board}, view ${view.view})`;
  const image = $("#view-image");
  image.src = view.image_url;
  image.dataset.view = view.view;
  const layer = $("#view-books");
  layer.replaceChildren();
  for (const book of view.books) {
    const left = (100 * book.column_left) / view.width_px;
    const width = (100 * Math.max(book.column_right - book.column_left, 2)) / view.width_px;
    const name = book.title_guess || `book ${book.index}`;
    const middle = (book.column_left + book.column_right) / 2;
    layer.append(el("button", {
      type: "button", class: `view-book${book.partial ? " partial" : ""}`,
      "data-index": book.index, "aria-label": `ask for ${name}`, title: name,
      style: { left: `${left.toFixed(3)}%`, width: `${width.toFixed(3)}%` },
      onclick: () => ask({ shelf: view.shelf, board: view.board, view: view.view, column_px: middle }, name),
    }));
  }
}

// --- requests -------------------------------------------------------------------------
function showRequests() {
  const mine = [...requests.values()].filter((r) => r.mine).sort((a, b) => b.id - a.id);
  const list = $("#my-requests");
  list.replaceChildren();
  for (const request of mine) {
    const open = request.state === "queued" || request.state === "running";
    const where = request.queue_position ? ` · number ${request.queue_position} in the queue` : "";
    list.append(el("li", { class: "request-item", "data-request-id": request.id, "data-state": request.state },
      el("div", {}, el("span", { class: "state", "data-state": request.state, text: request.state }),
        " ", el("span", { class: "book-title", text: request.title || `shelf ${request.shelf}/${request.board}` })),
      el("div", { class: "muted small" }, `request ${request.id}${where}${request.reason ? ` · ${request.reason}` : ""}`),
      open ? el("button", { type: "button", class: "cancel", onclick: () => cancel(request.id) }, "Cancel") : null));
  }
  if (!mine.length) list.append(el("li", { class: "muted", text: "None yet: search or click a book." }));
  const waiting = [...requests.values()].filter((r) => r.state === "queued").length;
  const running = [...requests.values()].some((r) => r.state === "running");
  $("#queue-summary").textContent = `${running ? "one request running, " : ""}${waiting} waiting in the queue`;
}

async function cancel(id) {
  try {
    const done = await change("DELETE", `/api/requests/${id}`);
    requests.set(done.id, done);
    showRequests();
    say(`Request ${id} ${done.state}.`, "ok");
  } catch (error) {
    say(`Could not cancel request ${id}: ${error.message}`, "error");
  }
}

async function main() {
  await startSession();
  $("#search-form").addEventListener("submit", (event) => { event.preventDefault(); runSearch(); });
  $("#more-results").addEventListener("click", () => runSearch(true));
  drawMap();
  live({
    robot: showRobot,
    request: (request) => { requests.set(request.id, request); showRequests(); },
    view: showView,
  });
  showRequests();
  document.body.dataset.ready = "yes";
}

main().catch((error) => say(`The page could not start: ${error.message}`, "error"));
