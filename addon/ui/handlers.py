"""App handlers registered and removed as a set (bpy.app.handlers lists)."""


def handler_set(pairs):
    """(register, unregister) for (handler list, function) pairs: each function is added once, and
    removed however often it was added."""

    def register():
        for handlers, fn in pairs:
            if fn not in handlers:
                handlers.append(fn)

    def unregister():
        for handlers, fn in pairs:
            while fn in handlers:
                handlers.remove(fn)

    return register, unregister
