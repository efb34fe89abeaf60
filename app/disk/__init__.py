"""Files on disk below the write path: safe reads, PNG chunks, messages, kinds."""
