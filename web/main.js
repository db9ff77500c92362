// main.js — wires the page: the live view (view.js) and the check (check.js).
// URL options: ?check runs the check at once; &count=N sets the uniform set's
// size (default 65536); &exact asks every row to be exact, not only within
// bound; &plant makes the reference wrong on purpose (the page's own test:
// the check must then say FAIL).
import { runCheck, verdict } from "./check.js";

const params = new URLSearchParams(location.search);
const status = document.getElementById("status");
const tbody = document.querySelector("#rows tbody");

function addRow(r) {
  const tr = document.createElement("tr");
  const cls = r.result === "exact" ? "exact" : r.result === "within bound" ? "within" : "beyond";
  for (const v of [r.method, r.set, r.frames, r.differ, r.beyond, r.result]) {
    const td = document.createElement("td");
    td.textContent = v;
    tr.appendChild(td);
  }
  tr.lastChild.className = cls;
  tbody.appendChild(tr);
}

async function check() {
  const button = document.getElementById("run");
  button.disabled = true;
  tbody.textContent = "";
  status.textContent = "running…";
  try {
    const count = Number(params.get("count") || 65536);
    const result = await runCheck({ uniformCount: count, plant: params.has("plant"), onRow: addRow });
    const line = verdict(result, params.has("exact"));
    document.getElementById("adapter").textContent = `WebGPU adapter: ${result.adapter}`;
    status.textContent = line;
    console.log(line);
  } catch (e) {
    const line = `onb check: FAIL (${e.message || e})`;
    status.textContent = line;
    console.log(line);
  } finally {
    button.disabled = false;
  }
}

document.getElementById("run").addEventListener("click", check);
if (params.has("check")) check();

// The live view is its own module, so a browser without WebGPU still gets
// the check's message.
import("./view.js").then((v) => v.start(params)).catch((e) => {
  document.getElementById("timing").textContent = `live view: ${e.message || e}`;
});
