"""The lab's state without its window: the scene being edited with its undo
history, the documents it opens and saves, crash recovery, the user's settings
and recent files, camera control, picking, the instruments' logic, the
lecture player, screenshots, recording and the soak's script. Nothing here
imports ImGui or app.gui (tests/test_architecture.py), so a test, the soak or
a lecture runner drives it without a window; app.gui draws it."""
