/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "demExchange.H"

#include <cmath>
#include <cstring>

Foam::demExchange::demExchange
(
    stirtank::LiggghtsBridge& dem,
    const bool pullsOmega,
    const bool implicitDrag,
    const bool pushesTorque
)
:
    dem_(dem),
    pullsOmega_(pullsOmega),
    implicit_(implicitDrag),
    pushesTorque_(pushesTorque),
    size_(-1),
    x_(nullptr),
    v_(nullptr),
    r_(nullptr),
    omega_(nullptr),
    force_(nullptr),
    K_(nullptr),
    uf_(nullptr),
    torque_(nullptr)
{}


Foam::demExchange::~demExchange()
{
    for (double** a : {x_, v_, r_, omega_, force_, K_, uf_, torque_})
    {
        stirtank::LiggghtsBridge::release(a);
    }
}


bool Foam::demExchange::finitePosition(const label i) const
{
    return
        std::isfinite(x_[i][0]) && std::isfinite(x_[i][1])
     && std::isfinite(x_[i][2]);
}


bool Foam::demExchange::finiteVelocity(const label i) const
{
    return
        std::isfinite(v_[i][0]) && std::isfinite(v_[i][1])
     && std::isfinite(v_[i][2]);
}


void Foam::demExchange::pull()
{
    const int maxTag = dem_.maxTag();
    if (maxTag != size_)
    {
        dem_.allocate(x_, 3, 0);
        dem_.allocate(v_, 3, 0);
        dem_.allocate(r_, 1, 0);
        dem_.allocate(force_, 3, 0);
        if (pullsOmega_)
        {
            dem_.allocate(omega_, 3, 0);
        }
        if (implicit_)
        {
            dem_.allocate(K_, 1, 0);
            dem_.allocate(uf_, 3, 0);
        }
        if (pushesTorque_)
        {
            dem_.allocate(torque_, 3, 0);
        }
        size_ = maxTag;
    }
    if (size_ > 0)
    {
        dem_.pull("x", "vector-atom", x_);
        dem_.pull("v", "vector-atom", v_);
        dem_.pull("radius", "scalar-atom", r_);
        if (pullsOmega_)
        {
            dem_.pull("omega", "vector-atom", omega_);
        }
    }
}


void Foam::demExchange::clearPushed()
{
    if (size_ <= 0)  // no arrays without particles
    {
        return;
    }
    std::memset(force_[0], 0, sizeof(double)*3*size_);
    if (implicit_)
    {
        std::memset(K_[0], 0, sizeof(double)*size_);
        std::memset(uf_[0], 0, sizeof(double)*3*size_);
    }
    if (pushesTorque_)
    {
        std::memset(torque_[0], 0, sizeof(double)*3*size_);
    }
}


void Foam::demExchange::push() const
{
    if (size_ <= 0)
    {
        return;
    }
    dem_.pushFluidForce
    (
        force_,
        implicit_ ? K_ : nullptr,
        implicit_ ? uf_ : nullptr
    );
    if (pushesTorque_)
    {
        dem_.push("hdtorque", "vector-atom", torque_);
    }
}
