"""The long-running companion: reconnecting link, goals over a local control socket."""
