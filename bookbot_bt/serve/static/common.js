// Shared by the reader's and the operator's page: the live stream, the robot's badge,
// the tree and the map. Plain ES modules, no build step.

export const $ = (selector, root = document) => root.querySelector(selector);

export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === null || value === undefined || value === false) continue;
    if (key === "class") node.className = value;
    else if (key === "text") node.textContent = value;
    else if (key === "style") Object.assign(node.style, value); // CSSOM: allowed by the CSP
    else if (key.startsWith("on")) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? "" : String(value));
  }
  for (const child of children) {
    if (child !== null && child !== undefined) {
      node.append(child instanceof Node ? child : document.createTextNode(String(child)));
    }
  }
  return node;
}

// JSON over fetch; throws an Error carrying the status and the server's message.
export async function api(method, path, { body, headers = {} } = {}) {
  const options = { method, headers: { ...headers }, credentials: "same-origin" };
  if (body !== undefined) {
    options.headers["Content-Type"] = "application/json";
    options.body = JSON.stringify(body);
  }
  const response = await fetch(path, options);
  const text = await response.text();
  const data = text ? JSON.parse(text) : null;
  if (!response.ok) {
    let detail = data && data.detail;
    if (Array.isArray(detail)) detail = detail.map((d) => d.msg).join("; ");
    const error = new Error(detail || `${response.status} ${response.statusText}`);
    error.status = response.status;
    throw error;
  }
  return data;
}

// The live channel: Server-Sent Events at /api/events (the browser reconnects by itself).
export function live(handlers) {
  const source = new EventSource("/api/events");
  for (const [kind, handler] of Object.entries(handlers)) {
    source.addEventListener(kind, (event) => handler(JSON.parse(event.data)));
  }
  source.addEventListener("open", () => document.body.dataset.live = "open");
  source.addEventListener("error", () => document.body.dataset.live = "reconnecting");
  return source;
}

export function showRobot(robot) {
  const badge = $("#robot-state");
  badge.dataset.state = robot.state;
  let text = `robot: ${robot.state}`;
  if (robot.request && robot.request.title) text += ` · ${robot.request.title}`;
  else if (robot.state === "busy" && robot.tree) text += ` · ${robot.tree.replace("_", " ")}`;
  badge.textContent = text;
  badge.title = robot.reason || "";
  showTree(robot);
  showRobotOnMap(robot.pose);
}

// Every node of the tree, nested by parent, with its status (no node limit).
export function showTree(robot) {
  $("#tree-name").textContent = robot.tree ? `(${robot.tree})` : "";
  const root = $("#tree");
  const items = new Map();
  const fresh = el("ul", { class: "tree" });
  fresh.id = "tree";
  for (const node of robot.nodes) {
    const label = el("span", { class: "node-name", text: node.name });
    const status = el("span", { class: "node-status", text: node.status.toLowerCase() });
    const item = el("li", {
      "data-node-id": node.id, "data-status": node.status, "data-kind": node.kind,
      title: node.feedback || node.kind,
    }, status, " ", label, node.feedback ? el("span", { class: "node-feedback", text: node.feedback }) : null);
    items.set(node.id, item);
    const parent = node.parent !== null ? items.get(node.parent) : null;
    if (parent) {
      let list = parent.querySelector(":scope > ul");
      if (!list) { list = el("ul"); parent.append(list); }
      list.append(item);
    } else {
      fresh.append(item);
    }
  }
  root.replaceWith(fresh);
}

// --- the map ------------------------------------------------------------------------
const SVG = "http://www.w3.org/2000/svg";
let mapBox = null;

function svg(tag, attrs) {
  const node = document.createElementNS(SVG, tag);
  for (const [key, value] of Object.entries(attrs)) node.setAttribute(key, String(value));
  return node;
}

// World x to the right, world y up (the SVG's y is flipped).
export async function drawMap() {
  const plan = await api("GET", "/api/map");
  const map = $("#map");
  const xs = [], ys = [];
  for (const shelf of plan.shelves) for (const [x, y] of shelf.footprint) { xs.push(x); ys.push(y); }
  for (const [x, y] of Object.values(plan.graph.nodes)) { xs.push(x); ys.push(y); }
  for (const pose of Object.values(plan.poses)) { xs.push(pose.x_m); ys.push(pose.y_m); }
  const pad = 0.6;
  const [x0, x1] = [Math.min(...xs) - pad, Math.max(...xs) + pad];
  const [y0, y1] = [Math.min(...ys) - pad, Math.max(...ys) + pad];
  mapBox = { x0, y1 };
  map.setAttribute("viewBox", `0 0 ${(x1 - x0).toFixed(3)} ${(y1 - y0).toFixed(3)}`);
  const px = (x) => +(x - x0).toFixed(3), py = (y) => +(y1 - y).toFixed(3);
  for (const [a, b] of plan.graph.edges) {
    const [ax, ay] = plan.graph.nodes[a], [bx, by] = plan.graph.nodes[b];
    map.append(svg("line", { x1: px(ax), y1: py(ay), x2: px(bx), y2: py(by), class: "aisle" }));
  }
  for (const shelf of plan.shelves) {
    const points = shelf.footprint.map(([x, y]) => `${px(x)},${py(y)}`).join(" ");
    const poly = svg("polygon", { points, class: "shelf", "data-shelf": shelf.id });
    const title = svg("title", {}); title.textContent = `shelf ${shelf.id} (${shelf.boards} boards)`;
    poly.append(title);
    map.append(poly);
    const cx = shelf.footprint.reduce((s, p) => s + p[0], 0) / 4;
    const cy = shelf.footprint.reduce((s, p) => s + p[1], 0) / 4;
    const label = svg("text", { x: px(cx), y: py(cy), class: "shelf-label" });
    label.textContent = shelf.id;
    map.append(label);
  }
  const desk = plan.poses.home;
  if (desk) {
    map.append(svg("rect", { x: px(desk.x_m) - 0.25, y: py(desk.y_m) - 0.25, width: 0.5, height: 0.5, class: "desk" }));
    const label = svg("text", { x: px(desk.x_m), y: py(desk.y_m) + 0.55, class: "desk-label" });
    label.textContent = "desk";
    map.append(label);
  }
  const robot = svg("g", { id: "robot" });
  robot.append(svg("circle", { cx: 0, cy: 0, r: 0.25, class: "robot-body" }));
  robot.append(svg("line", { x1: 0, y1: 0, x2: 0.35, y2: 0, class: "robot-heading" }));
  map.append(robot);
  if (lastPose) showRobotOnMap(lastPose);
}

let lastPose = null;
export function showRobotOnMap(pose) {
  lastPose = pose;
  const robot = $("#robot");
  if (!robot || !mapBox) return;
  const x = pose.x_m - mapBox.x0, y = mapBox.y1 - pose.y_m;
  const degrees = -pose.theta_rad * 180 / Math.PI;
  robot.setAttribute("transform", `translate(${x.toFixed(3)} ${y.toFixed(3)}) rotate(${degrees.toFixed(1)})`);
  robot.dataset.x = pose.x_m; robot.dataset.y = pose.y_m;
}

export function say(text, kind = "info") {
  const message = $("#message");
  message.textContent = text;
  message.dataset.kind = kind;
}
