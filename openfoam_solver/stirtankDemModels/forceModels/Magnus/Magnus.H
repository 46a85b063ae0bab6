/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::Magnus

Description
    Magnus (spin) lift, two forms (MagnusCoeffs { form thesis|ownSpin; }):

    thesis (Eq. 24), on the relative rotation W = 0.5 wc - omega:
        f = pi/8 dp^3 rhoF (Re/ReW) CL (W x (u - v))
        CL = 0.45 + (Re/ReW - 0.45) exp(-0.05684 Re^0.3 ReW^0.4)
        Re = rhoF |u - v| dp/muF,  ReW = rhoF |W| dp^2/muF
    It counts the fluid's own rotation, which Saffman already holds: a
    non-spinning particle in shear gets a Magnus force against Saffman's
    (the thesis's finding, section 5.2.2).
    As written, CL ~ Re/ReW for slow relative rotation, so the force grows
    like |u - v|^3/|W| as W -> 0: a particle at rest in a barely sheared
    fluid can get a large force (no cap here: the thesis form is the thesis
    form; use ownSpin for production runs).

    ownSpin (Rubinow and Keller), the particle's own spin alone:
        f = pi/8 dp^3 rhoF (omega x (v - u))
    zero for a particle that does not spin, so it adds to Saffman's lift
    without counting the shear twice.

    Reads the particle spin: the DEM must transfer omega (spinCoupling).
    The fluid takes the reaction in both VANS forms.

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (Magnus);
    MagnusCoeffs
    {
        form                thesis;
    }

    | Property | Description | Required | Default |
    |----------|-------------|----------|---------|
    | form | thesis (Eq. 24 on 0.5 curl u - omega) or ownSpin | no | thesis |

\*---------------------------------------------------------------------------*/

#ifndef Magnus_H
#define Magnus_H

#include "forceModel.H"

namespace Foam
{
namespace forceModels
{

class Magnus
:
    public forceModel
{
    //- true: thesis Eq. 24; false: own spin (Rubinow-Keller)
    const bool thesisForm_;

    static bool readForm(const dictionary& coeffs);

public:

    TypeName("Magnus");

    Magnus(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        if (thesisForm_)
        {
            fields_.vorticity();
        }
    }

    virtual vector force(const particleSample& s) const;

    virtual bool reactsOnFluid(const vansForm) const
    {
        return true;
    }

    virtual bool needsOmega() const
    {
        return true;
    }
};

} // namespace forceModels
} // namespace Foam

#endif
