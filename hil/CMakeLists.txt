# hil: the HIL processes (hil-controller, hil-plant, hil-run), in layers by what each may touch.
# One target per folder; dependencies point one way, downwards in this list:
#   hil/process  hil_process  process supervision and what the mains share (launcher, children,
#                             signals, options, scenario -> node configurations)
#   hil/bridge   hil_bridge   the DDS threads of a process (Cyclone DDS)
#   hil/log      hil_log      CSV logs, the log thread, JSON summaries, the run join (files, JSON)
#   hil/loop     hil_loop     the RT loops and the bus glue (SocketCAN, clocks, threads)
#   hil/node     hil_node     the node logic: frames in, frames and records out (pure: no sockets,
#                             DDS, files or JSON)
# docs/architecture.md and docs/hil.md.
add_subdirectory(node)
add_subdirectory(loop)
add_subdirectory(log)
add_subdirectory(bridge)
add_subdirectory(process)
