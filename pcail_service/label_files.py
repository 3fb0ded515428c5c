"""Label and campaign files over HTTP: bounded uploads and media types."""

from __future__ import annotations

from fastapi import HTTPException, UploadFile, status

MAX_LABEL_FILE_BYTES = 16 * 2**20
"""Largest label-set or campaign file accepted (a 100k-item campaign in CSV
is about 4 MiB)."""
MEDIA = {
    "json": "application/json",
    "labelstudio": "application/json",
    "csv": "text/csv; charset=utf-8",
}


async def read_upload(file: UploadFile) -> bytes:
    """The uploaded file's bytes; 413 past :data:`MAX_LABEL_FILE_BYTES`."""
    data = await file.read(MAX_LABEL_FILE_BYTES + 1)
    if len(data) > MAX_LABEL_FILE_BYTES:
        raise HTTPException(
            status.HTTP_413_CONTENT_TOO_LARGE,
            f"{file.filename or 'file'}: over the {MAX_LABEL_FILE_BYTES} bytes a "
            "label file may have",
        )
    return data
