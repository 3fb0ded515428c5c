"""Users, login tokens and API tokens."""

from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel, ConfigDict, Field

from backend.models import Role

Email = Field(pattern=r"^[^@\s]+@[^@\s]+$", max_length=255)


class UserBase(BaseModel):
    """What identifies a user and what they may do."""

    email: str = Email
    full_name: str = Field(default="", max_length=255)
    role: Role = Role.researcher


class UserCreate(UserBase):
    """A new user with their initial password."""

    password: str = Field(min_length=8, max_length=256)


class UserUpdate(BaseModel):
    """Changes to a user; absent fields stay as they are."""

    full_name: str | None = Field(default=None, max_length=255)
    role: Role | None = None
    is_active: bool | None = None
    password: str | None = Field(default=None, min_length=8, max_length=256)


class UserPublic(UserBase):
    """A user as the API shows them (never the password hash)."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    is_active: bool
    created_at: datetime


class LoginToken(BaseModel):
    """The bearer token a login returns (OAuth2 password flow)."""

    access_token: str
    token_type: str = "bearer"
    expires_at: datetime


class ApiTokenBase(BaseModel):
    """A named token for scripts."""

    name: str = Field(min_length=1, max_length=100)


class ApiTokenCreate(ApiTokenBase):
    """A token to make, valid this many days."""

    expires_in_days: int = Field(default=90, ge=1, le=3650)


class ApiTokenPublic(ApiTokenBase):
    """A token as listed: its first characters, never its secret."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    prefix: str
    created_at: datetime
    expires_at: datetime
    revoked_at: datetime | None


class ApiTokenSecret(ApiTokenPublic):
    """A token just made: the only time its secret is shown."""

    token: str
