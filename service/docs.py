"""``/docs`` and ``/redoc`` served with every asset from the service itself (no CDN).

Swagger UI (npm ``swagger-ui-dist``) and ReDoc (npm ``redoc``, its standalone
bundle) are vendored unchanged under ``service/static/`` with their licences;
``/static`` serves them and the viewer's files. Nothing in a served page names
another host, so the pages work on a machine without internet.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_html
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

from service.openapi import install_openapi

__all__ = ["STATIC_DIR", "install_docs"]

STATIC_DIR = Path(__file__).resolve().parent / "static"

#: Swagger UI options: no online validator badge (it would call another host).
_SWAGGER_PARAMETERS = {"validatorUrl": None, "tryItOutEnabled": True}


def install_docs(app: FastAPI) -> None:
    """Mount ``/static`` and add ``/docs`` and ``/redoc`` pages that load only local assets.

    Create the app with ``docs_url=None, redoc_url=None`` so FastAPI's CDN pages are absent.
    Also installs the OpenAPI post-processing (:mod:`service.openapi`).
    """
    install_openapi(app)
    app.mount("/static", StaticFiles(directory=STATIC_DIR), name="static")
    openapi_url = app.openapi_url or "/openapi.json"
    title = app.title

    @app.get("/docs", include_in_schema=False)
    def swagger_ui() -> HTMLResponse:
        return get_swagger_ui_html(
            openapi_url=openapi_url,
            title=f"{title} - API",
            swagger_js_url="/static/swagger-ui/swagger-ui-bundle.js",
            swagger_css_url="/static/swagger-ui/swagger-ui.css",
            swagger_favicon_url="/static/swagger-ui/favicon-32x32.png",
            oauth2_redirect_url=None,
            swagger_ui_parameters=_SWAGGER_PARAMETERS,
        )

    @app.get("/redoc", include_in_schema=False)
    def redoc() -> HTMLResponse:
        return get_redoc_html(
            openapi_url=openapi_url,
            title=f"{title} - API reference",
            redoc_js_url="/static/redoc/redoc.standalone.js",
            redoc_favicon_url="/static/swagger-ui/favicon-32x32.png",
            with_google_fonts=False,
        )
