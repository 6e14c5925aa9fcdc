"""The remote-browsing web service (`bookbot serve`, docs/serve.md).

- `link`: the one interface between the service and a robot (requests in; states, tree
  snapshots and shelf views out);
- `worker`: the robot behind it, run by its own thread over the executive;
- `store`: the catalogue, sessions and requests in SQLite;
- `service`: the queue between the store and the robot; `app`: the ASGI app on top.

Nothing here is imported by the rest of the package; FastAPI and uvicorn (the `serve`
extra) are needed only by `app` and the `bookbot serve` command.
"""
