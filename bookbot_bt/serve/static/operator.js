// The operator's page: halt and resume, and the whole queue (with readers), live.
import { $, api, drawMap, el, live, say, showRobot } from "/static/common.js";

let token = sessionStorage.getItem("bookbot-operator") || "";

function auth() {
  return { Authorization: `Bearer ${token}` };
}

async function control(action) {
  try {
    const robot = await api("POST", `/api/robot/${action}`, { headers: auth() });
    showRobot(robot);
    say(`Robot ${robot.state}.`, "ok");
  } catch (error) {
    say(error.status === 401 ? "The operator token is wrong." : `Could not ${action}: ${error.message}`, "error");
  }
}

let refreshing = null;
function refreshQueue() {
  // Coalesced: one fetch at a time, however many events arrive.
  if (refreshing) return;
  refreshing = api("GET", "/api/requests", { headers: token ? auth() : {} })
    .then(showQueue).catch((error) => say(error.message, "error"))
    .finally(() => { refreshing = null; });
}

function showQueue(queue) {
  const body = $("#queue tbody");
  body.replaceChildren();
  for (const r of queue.items) {
    const open = r.state === "queued" || r.state === "running";
    body.append(el("tr", { "data-request-id": r.id, "data-state": r.state },
      el("td", { text: r.id }),
      el("td", {}, el("span", { class: "state", "data-state": r.state, text: r.state })),
      el("td", { text: r.reader || "—" }),
      el("td", { text: r.title || r.book_id || "—" }),
      el("td", { text: `${r.shelf}/${r.board}` }),
      el("td", { text: r.reason || "" }),
      el("td", {}, open ? el("button", { type: "button", class: "cancel", onclick: () => cancel(r.id) }, "Cancel") : null)));
  }
}

async function cancel(id) {
  try {
    await api("DELETE", `/api/requests/${id}`, { headers: auth() });
    refreshQueue();
  } catch (error) {
    say(`Could not cancel request ${id}: ${error.message}`, "error");
  }
}

function main() {
  $("#token-input").value = token;
  $("#token-form").addEventListener("submit", (event) => {
    event.preventDefault();
    token = $("#token-input").value.trim();
    sessionStorage.setItem("bookbot-operator", token);
    say("Token set.", "ok");
    refreshQueue();
  });
  $("#halt-button").addEventListener("click", () => control("halt"));
  $("#resume-button").addEventListener("click", () => control("resume"));
  drawMap();
  live({
    robot: (robot) => { showRobot(robot); $("#robot-reason").textContent = robot.reason || ""; },
    request: refreshQueue,
  });
  refreshQueue();
  document.body.dataset.ready = "yes";
}

main();
